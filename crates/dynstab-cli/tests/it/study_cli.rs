//! `dynstab study`: every case equals the single command on its variant (written out as the
//! files a user would write), sharding, threads and resuming change nothing, a failing case is
//! a row with its error, and bad plans are refused by name.

use std::path::{Path, PathBuf};

use dynstab::aircraft::Aircraft;
use dynstab::commands::study::plan::StudyPlan;
use dynstab::commands::study::{self, table::StudyTable};
use dynstab::geometry::transform::SurfaceField;
use dynstab::io::avl;

use crate::cli_support::{fails, json, path_str, repo, write};

/// Runs `dynstab study ARGS` (must succeed) and returns its JSON summary.
fn study_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["study"];
    all.extend_from_slice(args);
    all.push("--json");
    json(&all)
}

fn read(path: &Path, plan: &Path) -> StudyTable {
    let plan = StudyPlan::read(plan).unwrap();
    study::read_table(path, &plan).unwrap()
}

fn real(t: &StudyTable, column: &str, row: usize) -> f64 {
    t.real(column)
        .unwrap_or_else(|| panic!("no column {column}"))[row]
        .unwrap_or_else(|| panic!("{column} empty in row {row}"))
}

/// Asserts `got` equals `want` to 1e-12 relative (of the larger magnitude, 1e-12 absolute
/// near zero).
fn close(got: f64, want: f64, what: &str) {
    let tol = 1e-12 * want.abs().max(got.abs()).max(1e-3);
    assert!(
        (got - want).abs() <= tol,
        "{what}: study {got} vs command {want}"
    );
}

/// The row's trim and modes against `dynstab modes … --json` of the same variant.
fn assert_row_is_modes(t: &StudyTable, row: usize, modes: &serde_json::Value) {
    let trim = &modes["trim"];
    for (column, key) in [
        ("trim.alpha_rad", "alpha_rad"),
        ("trim.elevator_rad", "elevator_rad"),
        ("trim.thrust_N", "thrust_N"),
        ("trim.lift_coefficient", "lift_coefficient"),
    ] {
        close(real(t, column, row), trim[key].as_f64().unwrap(), column);
    }
    let named = modes["modes"].as_array().unwrap();
    assert!(named.len() >= 4, "{modes}");
    for m in named {
        let name = m["name"].as_str().unwrap();
        let roots = m["eigenvalues"].as_array().unwrap();
        let root = roots
            .iter()
            .find(|r| r[1].as_f64().unwrap() > 0.0)
            .or_else(|| {
                roots
                    .iter()
                    .max_by(|a, b| a[0].as_f64().unwrap().total_cmp(&b[0].as_f64().unwrap()))
            })
            .unwrap();
        close(
            real(t, &format!("{name}.real_per_s"), row),
            root[0].as_f64().unwrap(),
            name,
        );
        close(
            real(t, &format!("{name}.imag_rad_s"), row),
            root[1].as_f64().unwrap(),
            name,
        );
        if let Some(z) = m["damping_ratio"].as_f64() {
            close(real(t, &format!("{name}.zeta"), row), z, name);
            close(
                real(t, &format!("{name}.omega_n_rad_s"), row),
                m["natural_frequency_rad_s"].as_f64().unwrap(),
                name,
            );
        }
    }
    let levels = modes["flying_qualities"]["modes"].as_array().unwrap();
    for q in levels {
        let name = q["mode"].as_str().unwrap();
        let level = t.integer(&format!("{name}.level")).unwrap()[row];
        // The row keeps a mode's worst level over its criteria entries.
        let worst = levels
            .iter()
            .filter(|o| o["mode"] == q["mode"])
            .map(|o| o["level"].as_i64().unwrap())
            .max();
        assert_eq!(level, worst, "{name} level");
    }
}

const VTAIL_PLAN: &str = r#"
title = "V-tail and mass"
base = "uav-vtail47"
mass = "uav.mass"
speed = 20.0
class = "I"
category = "B"
[[parameter]]
surface = "V-tail 47 deg"
field = "dihedral_deg"
values = [32.0, 58.0]
[[parameter]]
field = "mass"
values = [3.0, 3.9]
"#;

fn vtail_plan(dir: &Path) -> PathBuf {
    std::fs::copy(repo().join("examples/uav.mass"), dir.join("uav.mass")).unwrap();
    PathBuf::from(write(dir, "vtail.toml", VTAIL_PLAN.as_bytes()))
}

#[test]
fn every_geometry_case_equals_modes_on_its_variant_files() {
    let dir = tempfile::tempdir().unwrap();
    let plan = vtail_plan(dir.path());
    let out = dir.path().join("r.csv");
    let summary = study_json(&[path_str(&plan), "-o", path_str(&out)]);
    assert_eq!(summary["cases"], 4);
    assert_eq!(summary["ok"], 4, "{summary}");
    let t = read(&out, &plan);
    let base = dynstab::io::load_geometry("uav-vtail47").unwrap();
    let mass = avl::read_mass(&repo().join("examples/uav.mass")).unwrap();
    for row in 0..4 {
        let dihedral = real(&t, "param.V-tail 47 deg.dihedral_deg", row);
        let m = real(&t, "param.mass", row);
        // The variant as a user writes it: the transformed AVL file, and a mass file of one
        // item with the new mass at the same CG and inertias.
        let g = base
            .with_surface_field("V-tail 47 deg", SurfaceField::DihedralDeg, dihedral)
            .unwrap();
        let avl_file = write(
            dir.path(),
            &format!("v{row}.avl"),
            avl::avl_text(&g).unwrap().as_bytes(),
        );
        let mut props = mass.properties;
        props.mass = m;
        let mass_file = write(
            dir.path(),
            &format!("v{row}.mass"),
            avl::mass_text(&props, mass.cg, mass.length_unit, mass.gravity.unwrap())
                .unwrap()
                .as_bytes(),
        );
        let flight = ["--mass", mass_file.as_str(), "--speed", "20"];
        let mut args = vec!["modes", avl_file.as_str()];
        args.extend(flight);
        args.extend(["--class", "I", "--category", "B", "--json"]);
        assert_row_is_modes(&t, row, &json(&args));
        // The derivatives: those of the aircraft `modes` flies, built by the loader every
        // command shares from the same two files. (`derivatives --write-aero` takes them at
        // the lattice's untrimmed reference, which differs in the sixth digit.)
        let input = dynstab::commands::input::AircraftInput {
            mass: Some(PathBuf::from(&mass_file)),
            speed: Some(20.0),
            ..dynstab::commands::input::AircraftInput::named(avl_file.as_str())
        };
        let loaded = input.load().unwrap();
        let d = loaded.aircraft.aero.linear().unwrap();
        for name in dynstab::aero::DERIVATIVE_NAMES {
            close(
                real(&t, &format!("aero.{name}"), row),
                d.get(name).unwrap(),
                name,
            );
        }
    }
    // The dihedral reaches the lattice: a steeper V-tail has less Cn_beta and more -Cl_beta.
    let (shallow, steep) = (0, 2);
    assert_eq!(real(&t, "param.V-tail 47 deg.dihedral_deg", steep), 58.0);
    assert!(real(&t, "aero.Cl_beta", steep) < real(&t, "aero.Cl_beta", shallow));
}

#[test]
fn derivative_mass_and_cg_parameters_of_an_aircraft_equal_modes_on_the_edited_file() {
    let dir = tempfile::tempdir().unwrap();
    let plan = write(
        dir.path(),
        "navion.toml",
        br#"
base = "navion"
class = "I"
category = "B"
[[parameter]]
field = "aero.Cn_beta"
apply = "add"
values = [-0.03, 0.04]
[[parameter]]
field = "Ixx"
apply = "scale"
values = [0.5, 2.0]
[[parameter]]
field = "xcg"
values = [0.22]
"#,
    );
    let out = dir.path().join("r.csv");
    let summary = study_json(&[&plan, "-o", path_str(&out)]);
    assert_eq!(summary["ok"], 4, "{summary}");
    let t = read(&out, Path::new(&plan));
    let navion = Aircraft::load_named_or_file("navion").unwrap();
    let cn_beta = navion.aero.linear().unwrap().get("Cn_beta").unwrap();
    for row in 0..4 {
        let mut a = navion.clone();
        *a.aero.linear_mut().unwrap().get_mut("Cn_beta").unwrap() +=
            real(&t, "param.aero.Cn_beta", row);
        a.mass.Ixx *= real(&t, "param.Ixx", row);
        close(
            real(&t, "aero.Cn_beta", row),
            cn_beta + real(&t, "param.aero.Cn_beta", row),
            "Cn_beta",
        );
        let file = write(
            dir.path(),
            &format!("a{row}.toml"),
            a.to_toml_string().unwrap().as_bytes(),
        );
        let modes = json(&[
            "modes",
            &file,
            "--xcg",
            "0.22",
            "--class",
            "I",
            "--category",
            "B",
            "--json",
        ]);
        assert_row_is_modes(&t, row, &modes);
    }
}

const GRID_PLAN: &str = r#"
base = "uav"
mass = "uav.mass"
speed = 20.0
class = "II"
category = "B"
[[parameter]]
field = "xcg"
range = [0.2, 0.4, 5]
[[parameter]]
field = "speed"
values = [16.0, 20.0, 25.0]
"#;

#[test]
fn shards_merged_threads_and_formats_all_give_the_unsharded_table() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        repo().join("examples/uav.mass"),
        dir.path().join("uav.mass"),
    )
    .unwrap();
    let plan = write(dir.path(), "grid.toml", GRID_PLAN.as_bytes());
    let p = |name: &str| dir.path().join(name);
    study_json(&[&plan, "-o", path_str(&p("one.csv")), "--threads", "1"]);
    study_json(&[&plan, "-o", path_str(&p("two.csv")), "--threads", "2"]);
    let one = std::fs::read(p("one.csv")).unwrap();
    assert_eq!(one, std::fs::read(p("two.csv")).unwrap(), "1 and 2 threads");
    let mut shards = Vec::new();
    for i in 1..=4 {
        let out = p(&format!("shard{i}.csv"));
        let s = study_json(&[&plan, "-o", path_str(&out), "--shard", &format!("{i}/4")]);
        // Round-robin: 15 cases in 4 shards are 4, 4, 4, 3.
        assert_eq!(s["cases_in_run"], if i < 4 { 4 } else { 3 });
        shards.push(out);
    }
    let mut args: Vec<&str> = vec!["study", "merge", "-o"];
    let merged = p("merged.csv");
    args.push(path_str(&merged));
    // Out of order on purpose: the merge sorts by case.
    for s in shards.iter().rev() {
        args.push(path_str(s));
    }
    args.push("--json");
    let summary = json(&args);
    assert_eq!(summary["ok"], 15, "{summary}");
    assert_eq!(std::fs::read(&merged).unwrap(), one, "4 shards merged");
    // A merge that lacks a shard says which cases are missing.
    let three: Vec<&str> = shards[..3].iter().map(|s| path_str(s)).collect();
    let partial = p("partial.csv");
    let mut args = vec!["study", "merge", "-o", path_str(&partial)];
    args.extend(three);
    fails(
        &args,
        &[
            "3 of the plan's 15 cases are in no shard",
            "first: 3, 7, 11",
        ],
    );
    // Parquet holds the same table as the CSV.
    study_json(&[&plan, "-o", path_str(&p("one.parquet"))]);
    assert_eq!(
        read(&p("one.parquet"), Path::new(&plan))
            .columns
            .iter()
            .map(|c| &c.values)
            .collect::<Vec<_>>(),
        read(&p("one.csv"), Path::new(&plan))
            .columns
            .iter()
            .map(|c| &c.values)
            .collect::<Vec<_>>(),
    );
}

#[test]
fn a_killed_study_resumes_to_the_uninterrupted_table() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        repo().join("examples/uav.mass"),
        dir.path().join("uav.mass"),
    )
    .unwrap();
    let plan = write(
        dir.path(),
        "long.toml",
        br#"
base = "uav"
mass = "uav.mass"
speed = 20.0
[[parameter]]
field = "xcg"
range = [0.2, 0.4, 60]
"#,
    );
    let p = |name: &str| dir.path().join(name);
    study_json(&[&plan, "-o", path_str(&p("whole.csv")), "--threads", "1"]);
    let out = p("killed.csv");
    let journal = p("killed.csv.journal");
    let mut child = std::process::Command::new(crate::cli_support::binary())
        .args(["study", &plan, "-o", path_str(&out), "--threads", "1"])
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    // Killed once at least 10 cases are journaled (the plan line plus 10 rows).
    loop {
        let lines = std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count());
        if lines >= 11 || start.elapsed().as_secs() > 60 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(
        !status.success(),
        "the study ended before it was killed: make it longer"
    );
    assert!(
        !out.exists(),
        "a killed study leaves no table, only its journal"
    );
    let summary = study_json(&[&plan, "-o", path_str(&out), "--resume"]);
    let resumed = summary["resumed"].as_u64().unwrap();
    assert!((10..60).contains(&resumed), "{summary}");
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(p("whole.csv")).unwrap()
    );
    assert!(!journal.exists());
    // Resuming a finished study runs nothing and rewrites the same table.
    let again = study_json(&[&plan, "-o", path_str(&out), "--resume"]);
    assert_eq!(again["resumed"], 60);
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(p("whole.csv")).unwrap()
    );
}

#[test]
fn a_case_that_fails_is_a_row_with_its_error_and_the_study_completes() {
    let dir = tempfile::tempdir().unwrap();
    let plan = write(
        dir.path(),
        "fail.toml",
        br#"
base = "navion"
[[parameter]]
field = "mass"
values = [1200.0, -5.0, 1300.0]
"#,
    );
    let out = dir.path().join("r.csv");
    let summary = study_json(&[&plan, "-o", path_str(&out)]);
    assert_eq!(summary["ok"], 2);
    assert_eq!(summary["failed"], 1);
    let t = read(&out, Path::new(&plan));
    assert_eq!(t.text("status").unwrap(), ["ok", "error", "ok"]);
    let error = &t.text("error").unwrap()[1];
    assert!(error.contains("mass"), "{error}");
    assert_eq!(t.real("trim.alpha_rad").unwrap()[1], None);
    assert!(t.real("trim.alpha_rad").unwrap()[2].is_some());
}

#[test]
fn bad_plans_are_refused_naming_the_plan_and_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let case = |name: &str, text: &str, needles: &[&str]| {
        let plan = write(dir.path(), name, text.as_bytes());
        let mut all = vec![plan.as_str()];
        all.extend_from_slice(needles);
        fails(&["study", &plan], &all);
    };
    case("k.toml", "base = \"navion\"\nsped = 3\n", &["sped"]);
    case(
        "f.toml",
        "base = \"navion\"\n[[parameter]]\nfield = \"Cn_beta\"\nvalues = [1]\n",
        &["unknown field 'Cn_beta'", "aero.NAME"],
    );
    case(
        "g.toml",
        "base = \"navion\"\n[[parameter]]\nsurface = \"Wing\"\nfield = \"dihedral_deg\"\nvalues = [1]\n",
        &["geometry field", "mass = FILE.mass"],
    );
    case(
        "d.toml",
        "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\ndistribution = { normal = [0.3, 0.01] }\n",
        &["lhs", "monte-carlo"],
    );
    case(
        "s.toml",
        "base = \"navion\"\n[sampling]\nmethod = \"lhs\"\n[[parameter]]\nfield = \"xcg\"\ndistribution = { normal = [0.3, 0.01] }\n",
        &["samples = N"],
    );
    case(
        "v.toml",
        "base = \"navion\"\n[[parameter]]\nfield = \"xcg\"\nvalues = [0.2]\nrange = [0, 1, 3]\n",
        &["exactly one of"],
    );
    fails(
        &["study", "examples/navion.toml"],
        &["navion.toml", "no base"],
    );
}
