"""Every function's `.to_dict()` equals the release binary's `--json` document for the same
arguments (wall-clock timings apart), and `repr()` is its text table: the package and the CLI
make the same library call (docs/python.md)."""

import re
from pathlib import Path

import pytest

import dynstab
from conftest import EXAMPLES, INTEROP, cli, cli_json, without_timings

E = str(EXAMPLES)
UAV, UAV_MASS = f"{E}/uav.avl", f"{E}/uav.mass"
DATA = f"{E}/data"
# A 4 s Navion flight record (design-input + simulate --sensor-noise; the CLI's test input).
FLIGHT = str(Path(__file__).resolve().parents[2] / "dynstab-cli/tests/snapshots/inputs/flight_navion.csv")

# (CLI words, function, positional, keyword arguments): the same run twice.
CASES = [
    (["trim", "navion"], dynstab.trim, "navion", {}),
    (["trim", "navion", "--gamma", "3", "--speed", "60"], dynstab.trim, "navion", dict(gamma=3, speed=60)),
    (["trim", "navion", "--bank", "30"], dynstab.trim, "navion", dict(bank=30)),
    (["trim", "f16", "--xcg", "0.3", "--altitude", "1000"], dynstab.trim, "f16", dict(xcg=0.3, altitude=1000)),
    (["modes", "navion", "--class", "I", "--category", "B"], dynstab.modes, "navion", dict(klass="I", category="B")),
    (["modes", "seed2-fighter", "--class", "IV", "--category", "A"], dynstab.modes, "seed2-fighter", dict(klass="IV", category="A")),
    (["modes", "roll-spiral-demo"], dynstab.modes, "roll-spiral-demo", {}),
    (["modes", UAV, "--mass", UAV_MASS, "--speed", "18"], dynstab.modes, UAV, dict(mass=UAV_MASS, speed=18)),
    (["bode", "seed2-fighter", "--from", "rudder", "--to", "beta", "--points", "40"], dynstab.bode, "seed2-fighter",
     dict(from_="rudder", to="beta", points=40)),
    (["bode", "navion", "--from", "elevator", "--to", "q"], dynstab.bode, "navion", {"from": "elevator", "to": "q"}),
    (["simulate", "navion", "--input", "elevator:3211:6:1", "--duration", "10"], dynstab.simulate, "navion",
     dict(input=["elevator:3211:6:1"], duration=10)),
    (["simulate", "seed2-fighter", "--input", "aileron:doublet:5:0.5", "--duration", "4", "--no-trim"], dynstab.simulate,
     "seed2-fighter", dict(input=["aileron:doublet:5:0.5"], duration=4, no_trim=True)),
    (["sweep", "navion", "--param", "Cm_alpha=-1.2,-0.6", "--input", "elevator:doublet:2:1", "--duration", "5"],
     dynstab.sweep, "navion", dict(param="Cm_alpha=-1.2,-0.6", input=["elevator:doublet:2:1"], duration=5)),
    (["dutch-roll", "navion", "--crosswind", "step:-5,1"], dynstab.dutch_roll, "navion", dict(crosswind=["step:-5,1"])),
    (["derivatives", "uav-vtail47", "--alpha", "2", "--beta", "-1"], dynstab.derivatives, "uav-vtail47", dict(alpha=2, beta=-1)),
    (["derivatives", UAV, "--mass", UAV_MASS, "--alpha", "3"], dynstab.derivatives, UAV, dict(mass=UAV_MASS, alpha=3)),
    (["geometry", "transport"], dynstab.geometry, "transport", {}),
    (["geometry", UAV, "--mass", UAV_MASS], dynstab.geometry, UAV, dict(mass=UAV_MASS)),
    (["fit", "forced", f"{DATA}/forced-pitch.csv", "--axis", "pitch"], dynstab.fit_forced, f"{DATA}/forced-pitch.csv",
     dict(axis="pitch")),
    (["fit", "free", f"{DATA}/free-wind-on.csv", "--wind-off", f"{DATA}/free-wind-off.csv", "--inertia", "0.05", "--speed", "15",
      "--density", "1.225", "--area", "0.48", "--span", "2.0"], dynstab.fit_free, f"{DATA}/free-wind-on.csv",
     dict(wind_off=f"{DATA}/free-wind-off.csv", inertia=0.05, speed=15, density=1.225, area=0.48, span=2.0)),
    (["fit", "static", f"{DATA}/static-beta.csv", "--angle", "beta"], dynstab.fit_static, f"{DATA}/static-beta.csv",
     dict(angle="beta")),
    (["identify", FLIGHT, "--aircraft", "navion", "--axes", "longitudinal"], dynstab.identify, FLIGHT,
     dict(aircraft="navion", axes="longitudinal")),
    (["identify", FLIGHT, "--aircraft", "navion", "--method", "frequency", "--band", "0.5,3"], dynstab.identify, FLIGHT,
     dict(aircraft="navion", method="frequency", band=[0.5, 3])),
    (["design-input", "--controls", "elevator,rudder", "--band", "0.2,2", "--period", "10", "--amplitude", "2,3"],
     dynstab.design_input, ["elevator", "rudder"], dict(band=[0.2, 2], period=10, amplitude=[2, 3])),
    (["oscillate", "uav", "--axis", "pitch", "--amplitude", "1", "--reduced-frequency", "0.2", "--cycles", "2",
      "--steps-per-cycle", "24", "--speed", "20"], dynstab.oscillate, "uav",
     dict(axis="pitch", amplitude=1, reduced_frequency=[0.2], cycles=2, steps_per_cycle=24, speed=20)),
    (["oscillate", "uav", "--method", "harmonic", "--axis", "yaw", "--amplitude", "1", "--reduced-frequency", "0.1,0.4",
      "--alpha", "3", "--beta", "2"], dynstab.oscillate, "uav",
     dict(method="harmonic", axis="yaw", amplitude=1, reduced_frequency=[0.1, 0.4], alpha=3, beta=2)),
    (["import", "vspaero", f"{INTEROP}/PR6_001_DegenGeom.qstab"], dynstab.import_vspaero,
     f"{INTEROP}/PR6_001_DegenGeom.qstab", {}),
    (["import", "vspaero", f"{INTEROP}/G103A_DegenGeom.polar"], dynstab.import_vspaero,
     f"{INTEROP}/G103A_DegenGeom.polar", {}),
]


def without_timing_lines(text):
    """The text without its wall-clock figures (`derivatives` prints a `time: influence … s`
    line, `oscillate` the solver's `setup … s, stepping … s`, its harmonic method `solves … s`)."""
    kept = [l for l in text.splitlines() if not l.lstrip().startswith("time:")]
    return re.sub(r"(setup|stepping|solves) [0-9.]+ s", r"\1 … s", "\n".join(kept))


def ids(case):
    return " ".join(Path(w).name if "/" in w else w for w in case[0])


@pytest.mark.parametrize("case", CASES, ids=[ids(c) for c in CASES])
def test_to_dict_is_the_cli_json_and_repr_its_table(case, recwarn):
    words, function, positional, options = case
    result = function(positional, **options)
    assert without_timings(result.to_dict()) == without_timings(cli_json(*words, "--json"))
    code, out, _ = cli(*words)
    assert code == 0
    assert without_timing_lines(repr(result)) == without_timing_lines(out.rstrip("\n"))


def test_geometry_and_derivatives_write_their_drawings(tmp_path):
    three_view, page, loading = tmp_path / "t.svg", tmp_path / "v.html", tmp_path / "l.svg"
    dynstab.geometry("uav", plot=three_view, html=page)
    svg = three_view.read_text()
    assert all(f'data-view="{v}"' in svg for v in ("top", "front", "side"))
    assert 'class="view3d"' in page.read_text()
    dynstab.derivatives("uav", alpha=4, plot=loading)
    assert "Wing: span loading" in loading.read_text()


def test_run_takes_the_whole_request_as_a_dict():
    request = {"aircraft": "navion", "speed": 60, "class": "I", "category": "B"}
    by_dict = dynstab.run("modes", request)
    by_keywords = dynstab.modes("navion", speed=60, klass="I", category="B")
    assert by_dict.to_dict() == by_keywords.to_dict()
    assert by_dict.to_dict() == cli_json("modes", "navion", "--speed", "60", "--class", "I", "--category", "B", "--json")


def test_state_space_document_is_the_cli_json_export():
    result = dynstab.state_space("navion")
    assert result.to_dict() == cli_json("export", "state-space", "navion", "--format", "json")


def test_report_json_is_the_page_s_embedded_document(tmp_path):
    page = tmp_path / "navion.html"
    code, _, err = cli("report", "navion", "-o", page)
    assert code == 0, err
    html = page.read_text()
    embedded = re.search(r'<script type="application/json" id="dynstab-data">(.*?)</script>', html, re.S)
    assert embedded, "the page embeds its JSON"
    import json

    result = dynstab.report("navion")
    assert without_timings(result.to_dict()) == without_timings(json.loads(embedded.group(1)))
    assert result.html.startswith("<!DOCTYPE html>")
    written = tmp_path / "py.html"
    dynstab.report("navion", output=written)
    assert written.stat().st_size > 10_000


def test_export_files_equal_the_files_the_cli_writes(tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    code, _, err = cli("export", "jsbsim", "navion", "-o", cli_dir)
    assert code == 0, err
    result = dynstab.export_jsbsim("navion", output=py_dir)
    cli_files = {p.relative_to(cli_dir).as_posix(): p.read_text() for p in cli_dir.rglob("*") if p.is_file()}
    py_files = {p.relative_to(py_dir).as_posix(): p.read_text() for p in py_dir.rglob("*") if p.is_file()}
    assert py_files == cli_files
    assert set(result.files) == set(cli_files)
    avl = tmp_path / "uav.avl"
    code, _, err = cli("export", "avl", "uav", "-o", avl)
    assert code == 0, err
    files = dynstab.export_avl("uav").files
    assert [name for name in files if name.endswith(".avl")] and \
        [text for name, text in files.items() if name.endswith(".avl")] == [avl.read_text()]
    py_avl = tmp_path / "py.avl"
    dynstab.export_avl("uav", output=py_avl)
    assert py_avl.read_text() == avl.read_text()


def test_the_uncertainty_keywords_are_the_cli_flags(tmp_path):
    """`samples=`/`seed=` (modes, bode) and `fit_forced(aircraft=, write_aero=)` as the CLI's
    `--samples/--seed` and `--aircraft/--write-aero` (docs/uncertainty.md)."""
    base = (EXAMPLES / "navion.toml").read_text()
    plane = tmp_path / "plane.toml"
    plane.write_text(base + "\n[aero.uncertainty]\nCn_r = 0.02\nCm_q = 1.0\n")
    p = str(plane)
    assert dynstab.modes(p, samples=50, seed=2).to_dict() == cli_json("modes", p, "--samples", "50", "--seed", "2", "--json")
    band = dynstab.bode(p, from_="rudder", to="beta", points=30, samples=20).to_dict()
    assert band == cli_json("bode", p, "--from", "rudder", "--to", "beta", "--points", "30", "--samples", "20", "--json")
    out_py, out_cli = tmp_path / "py.toml", tmp_path / "cli.toml"
    record = f"{DATA}/forced-pitch.csv"
    dynstab.fit_forced(record, axis="pitch", aircraft="navion", write_aero=out_py)
    code, _, err = cli("fit", "forced", record, "--axis", "pitch", "--aircraft", "navion", "--write-aero", str(out_cli))
    assert code == 0, err
    assert out_py.read_text() == out_cli.read_text()
    assert "[aero.uncertainty]" in out_py.read_text()
