//! Issue 22, items 2, 7, 11 and 21 from the command line, on files written here: every flying
//! command refuses an oversized geometry lattice at once (as `derivatives` does) and writes
//! nothing; an image plane across a surface is refused by name; the mass file's inertias are
//! checked as a rigid body's, before the apparent inertia; an AVL geometry runs with AVL's
//! core by default, and the outputs say which kernel ran. Diagnostics are looked for on stdout
//! and stderr together (warnings are moving to stderr, issue 22 item 19).

use std::path::Path;
use std::time::Instant;

use crate::cli_support::{self, path_str, repo, write};

fn example(name: &str) -> String {
    repo().join("examples").join(name).display().to_string()
}

/// Runs the binary: (exit code, stdout + stderr).
fn run(args: &[&str]) -> (i32, String) {
    let (code, out, err) = cli_support::run(args);
    (code, format!("{out}{err}"))
}

/// The uav with a wing of 30 × 500 panels, mirrored: 30,168 vortices.
fn big_uav(dir: &Path) -> String {
    let text = std::fs::read_to_string(example("uav.avl")).unwrap();
    let big = text.replacen(
        "8        1.0      24     1.0",
        "30       1.0      500    1.0",
        1,
    );
    assert_ne!(big, text);
    write(dir, "big.avl", big.as_bytes())
}

#[test]
fn every_flying_command_refuses_a_30000_vortex_geometry_at_once_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let big = big_uav(dir.path());
    let mass = example("uav.mass");
    let (code, derivatives) = run(&["derivatives", &big]);
    assert_eq!(code, 1, "{derivatives}");
    let message = "a lattice of 30168 vortices needs about 1317.0 s of processor time (estimate), \
                   more than the cap of 60.0 s";
    assert!(derivatives.contains(message), "{derivatives}");
    let report = dir.path().join("report.html");
    let csv = dir.path().join("run.csv");
    let common = ["--mass", mass.as_str(), "--speed", "20"];
    let commands: Vec<Vec<&str>> = vec![
        vec!["modes", &big],
        vec!["trim", &big],
        vec!["bode", &big, "--from", "elevator", "--to", "q"],
        vec!["simulate", &big, "--duration", "1", "-o", path_str(&csv)],
        vec!["report", &big, "-o", path_str(&report)],
    ];
    for mut args in commands {
        args.extend(common);
        let t = Instant::now();
        let (code, text) = run(&args);
        let seconds = t.elapsed().as_secs_f64();
        assert_eq!(code, 1, "{args:?}: {text}");
        assert!(text.contains(message), "{args:?}: {text}");
        assert!(text.contains("big.avl"), "{args:?}: {text}");
        assert!(seconds < 20.0, "{args:?} took {seconds} s");
    }
    assert!(!report.exists() && !csv.exists());
    // A command's own cap reaches the lattice: simulate within 1e-4 GiB refuses the small uav.
    let (code, text) = run(&[
        "simulate",
        &example("uav.avl"),
        "--mass",
        &mass,
        "--speed",
        "15",
        "--duration",
        "1",
        "--max-memory",
        "0.0001",
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("vortices needs about") && text.contains("GiB"),
        "{text}"
    );
}

#[test]
fn the_mass_files_inertias_are_checked_before_the_apparent_inertia_is_added() {
    let dir = tempfile::tempdir().unwrap();
    let file = |i: &str| {
        format!(
            "Lunit = 1.0 m\nMunit = 1.0 kg\nTunit = 1.0 s\ng = 9.81\nrho = 1.225\n\
             3.0  0.08  0.0  0.0  {i}  0.0  0.0  0.0\n"
        )
    };
    // No rigid body: refused as the file's, whatever the apparent mass.
    let bad = write(dir.path(), "bad.mass", file("0.01 0.01 0.0205").as_bytes());
    for apparent in ["on", "off"] {
        let (code, text) = run(&[
            "modes",
            &example("uav.avl"),
            "--mass",
            &bad,
            "--speed",
            "15",
            "--apparent-mass",
            apparent,
        ]);
        assert_eq!(code, 1, "{text}");
        assert!(
            text.contains("bad.mass: the mass and inertias it sums to about the CG")
                && text.contains("Ixx + Iyy ≥ Izz"),
            "{text}"
        );
    }
    // A flat, wing-like body (Iyy + Izz = Ixx): with the apparent inertia, which acts normal to
    // the wing, the sum is no rigid body's; that is no error (before: exit 1).
    let flat = write(dir.path(), "flat.mass", file("0.41 0.01 0.40").as_bytes());
    for extra in [&[][..], &["--xcg", "0.3"][..]] {
        let mut args = vec![
            "modes",
            &example("uav.avl"),
            "--mass",
            &flat,
            "--speed",
            "15",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        args.extend(extra.iter().map(|s| s.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, text) = run(&args);
        assert_eq!(code, 0, "{args:?}: {text}");
        assert!(text.contains("short_period"), "{text}");
    }
}

#[test]
fn an_image_plane_across_a_surface_is_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    // The uav's wing has dihedral from AVL Z 0 to 0.052: a ground plane at Zsym = 0.03 cuts it.
    let text = std::fs::read_to_string(example("uav.avl")).unwrap();
    let cut = text.replacen("0        0       0.0", "0        1       0.03", 1);
    assert_ne!(cut, text);
    let cut = write(dir.path(), "cut.avl", cut.as_bytes());
    let needles = [
        "surface 'Wing' crosses the image plane at body z = -0.03",
        "iZsym = 1, Zsym = 0.03",
    ];
    let (code, text) = run(&["derivatives", &cut]);
    assert_eq!(code, 1, "{text}");
    assert!(needles.iter().all(|n| text.contains(n)), "{text}");
    let out = dir.path().join("out.toml");
    let (code, text) = run(&[
        "modes",
        &cut,
        "--mass",
        &example("uav.mass"),
        "--speed",
        "15",
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(needles.iter().all(|n| text.contains(n)), "{text}");
    let (code, text) = run(&[
        "derivatives",
        &cut,
        "--mass",
        &example("uav.mass"),
        "--speed",
        "15",
        "--write-aero",
        path_str(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(!out.exists());
    // The plane below the whole aircraft (ground effect) is fine.
    let ground = write(
        dir.path(),
        "ground.avl",
        std::fs::read_to_string(example("uav.avl"))
            .unwrap()
            .replacen("0        0       0.0", "0        1       -0.5", 1)
            .as_bytes(),
    );
    let (code, text) = run(&["derivatives", &ground]);
    assert_eq!(code, 0, "{text}");
}

#[test]
fn an_avl_geometry_runs_with_avls_core_by_default_and_every_output_says_so() {
    let uav = example("uav.avl");
    let doc = cli_support::json(&["derivatives", &uav, "--json"]);
    assert_eq!(
        doc["vortex_core"],
        "AVL (Leishman R⁴, VRCOREC 0, VRCOREW 2)"
    );
    let explicit = cli_support::json(&["derivatives", &uav, "--json", "--vortex-core", "avl"]);
    assert_eq!(doc["body_axes"], explicit["body_axes"]);
    let off = cli_support::json(&["derivatives", &uav, "--json", "--vortex-core", "off"]);
    assert_eq!(off["vortex_core"], "off (singular Biot–Savart)");
    assert_ne!(doc["body_axes"]["Cm_alpha"], off["body_axes"]["Cm_alpha"]);
    let (code, text) = run(&["derivatives", &uav]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("vortex core: AVL (Leishman R⁴, VRCOREC 0, VRCOREW 2)"),
        "{text}"
    );
    for args in [vec!["modes", uav.as_str()], vec!["trim", uav.as_str()]] {
        let mut args = args;
        let mass = example("uav.mass");
        args.extend(["--mass", mass.as_str(), "--speed", "15"]);
        let (code, text) = run(&args);
        assert_eq!(code, 0, "{text}");
        assert!(
            text.contains("note: vortex kernel: AVL (Leishman R⁴, VRCOREC 0, VRCOREW 2)"),
            "{args:?}: {text}"
        );
        args.extend(["--vortex-core", "off"]);
        let (code, text) = run(&args);
        assert_eq!(code, 0, "{text}");
        assert!(
            text.contains("note: vortex kernel: off (singular Biot–Savart)"),
            "{text}"
        );
    }
    // The JSON documents of the flying commands name it too (`vortex_core`).
    let mass = example("uav.mass");
    for command in ["modes", "bode", "simulate"] {
        let mut args = vec![
            command,
            uav.as_str(),
            "--mass",
            mass.as_str(),
            "--speed",
            "15",
            "--json",
        ];
        match command {
            "simulate" => args.extend(["--duration", "1"]),
            "bode" => args.extend(["--from", "elevator", "--to", "q"]),
            _ => {}
        }
        let doc = cli_support::json(&args);
        assert_eq!(
            doc["vortex_core"], "AVL (Leishman R⁴, VRCOREC 0, VRCOREW 2)",
            "{command}: {doc}"
        );
    }
    // An aircraft file has no lattice and its documents no such key.
    let doc = cli_support::json(&["modes", "navion", "--json"]);
    assert!(doc.get("vortex_core").is_none(), "{doc}");
}
