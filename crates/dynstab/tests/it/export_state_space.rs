//! State-space export: the written matrices are the linearization's, with names and units, in
//! JSON, CSV and MATLAB/Octave form (python-control and Octave load them in
//! tools/crosscheck/check_state_space.py).

use dynstab::aircraft::Aircraft;
use dynstab::io::state_space::{StateSpaceFormat, render, state_space_export};
use dynstab::linear::linearize;
use dynstab::trim::TrimTarget;

fn navion() -> (Aircraft, dynstab::linear::Linearization) {
    let ac = Aircraft::load_named_or_file("navion").unwrap();
    let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    (ac, lin)
}

#[test]
fn json_holds_the_linearization_with_names_and_units() {
    let (ac, lin) = navion();
    let doc = state_space_export(&ac, &lin);
    let text = render(&doc, StateSpaceFormat::Json).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (model, ss) in [
        ("longitudinal", &lin.longitudinal),
        ("lateral", &lin.lateral),
    ] {
        let m = &v[model];
        let a = m["A"].as_array().unwrap();
        assert_eq!(a.len(), ss.order());
        for (i, row) in a.iter().enumerate() {
            for (j, x) in row.as_array().unwrap().iter().enumerate() {
                // Exact: the numbers are written with round-trip precision.
                assert_eq!(x.as_f64().unwrap(), ss.a[(i, j)], "{model} A[{i}][{j}]");
            }
        }
        assert_eq!(
            m["B"].as_array().unwrap()[0].as_array().unwrap().len(),
            ss.inputs.len()
        );
        assert_eq!(m["C"].as_array().unwrap().len(), ss.outputs.len());
        assert_eq!(m["D"].as_array().unwrap().len(), ss.outputs.len());
        for key in ["states", "inputs", "outputs"] {
            assert_eq!(
                m[key].as_array().unwrap().len(),
                m["units"][key].as_array().unwrap().len(),
                "{model} {key}"
            );
        }
    }
    assert_eq!(v["longitudinal"]["states"][0], "u");
    assert_eq!(v["longitudinal"]["units"]["states"][0], "m/s");
    assert_eq!(v["longitudinal"]["units"]["states"][2], "rad/s");
    assert_eq!(v["longitudinal"]["units"]["inputs"][1], "N");
    assert_eq!(v["longitudinal"]["units"]["outputs"][5], "g");
    assert_eq!(v["lateral"]["units"]["inputs"][2], "m/s");
}

#[test]
fn csv_has_one_row_per_entry_with_units() {
    let (ac, lin) = navion();
    let doc = state_space_export(&ac, &lin);
    let text = render(&doc, StateSpaceFormat::Csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "model,matrix,row,row_unit,column,column_unit,value"
    );
    let count = |s: &dynstab::linear::StateSpace| {
        let (n, m, p) = (s.order(), s.inputs.len(), s.outputs.len());
        n * n + n * m + p * n + p * m
    };
    assert_eq!(
        lines.clone().count(),
        count(&lin.longitudinal) + count(&lin.lateral)
    );
    let want = format!(
        "longitudinal,A,q,rad/s,w,m/s,{:?}",
        lin.longitudinal.a[(2, 1)]
    );
    assert!(lines.any(|l| l == want), "{want}");
}

#[test]
fn m_script_defines_structs_with_every_matrix() {
    let (ac, lin) = navion();
    let doc = state_space_export(&ac, &lin);
    let text = render(&doc, StateSpaceFormat::M).unwrap();
    for model in ["longitudinal", "lateral"] {
        for field in [
            "A",
            "B",
            "C",
            "D",
            "states",
            "inputs",
            "outputs",
            "state_units",
        ] {
            assert!(
                text.contains(&format!("{model}.{field} = ")),
                "{model}.{field}"
            );
        }
    }
    assert!(text.contains("longitudinal.states = {'u', 'w', 'q', 'theta'};"));
    assert!(text.contains(&format!("{:?}", lin.lateral.a[(1, 1)])));
    assert!(StateSpaceFormat::parse("mat").is_err());
}

#[test]
fn engine_model_inputs_say_throttle_fraction() {
    let ac = Aircraft::load_named_or_file("f16").unwrap();
    let lin = linearize(&ac, &TrimTarget::level(&ac)).unwrap();
    let doc = state_space_export(&ac, &lin);
    assert_eq!(doc.longitudinal.units.inputs[1], "throttle fraction");
    assert_eq!(doc.longitudinal.states.len(), 5);
    assert_eq!(doc.longitudinal.units.states[4], "engine model state");
}
