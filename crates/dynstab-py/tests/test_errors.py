"""Bad inputs raise DynstabError (a ValueError) with the CLI's message; nothing panics; the
validity warnings arrive as ValidityWarning."""

import math
import warnings

import pytest

import dynstab
from conftest import EXAMPLES, cli_error


def test_dynstab_error_is_a_value_error():
    assert issubclass(dynstab.DynstabError, ValueError)


def same_message(function, positional, options, *words):
    with pytest.raises(dynstab.DynstabError) as caught:
        function(positional, **options)
    assert str(caught.value) == cli_error(*words)
    return str(caught.value)


def test_a_missing_file_names_it_as_the_cli_does(tmp_path):
    missing = tmp_path / "nowhere.toml"
    message = same_message(dynstab.modes, str(missing), {}, "modes", missing)
    assert "nowhere.toml" in message


def test_a_bad_aircraft_file_names_file_line_and_field(tmp_path):
    text = (EXAMPLES / "navion.toml").read_text().replace("[mass]", "[mass]\nmas_typo = 3", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    message = same_message(dynstab.trim, str(bad), {}, "trim", bad)
    assert "bad.toml" in message and "line" in message and "mas_typo" in message


def test_a_negative_speed_and_an_out_of_range_flag_are_the_cli_s_errors():
    same_message(dynstab.trim, "navion", dict(speed=-5), "trim", "navion", "--speed", "-5")
    same_message(dynstab.oscillate, "uav", dict(axis="pitch", amplitude=1, reduced_frequency=[0.2], cycles=0),
                 "oscillate", "uav", "--axis", "pitch", "--amplitude", "1", "--reduced-frequency", "0.2", "--cycles", "0")
    same_message(dynstab.modes, "navion", dict(xcg=40), "modes", "navion", "--xcg", "40")
    same_message(dynstab.modes, "navion", dict(cl=0.5), "modes", "navion", "--cl", "0.5")


def test_a_bad_record_is_the_cli_s_error(tmp_path):
    lines = (EXAMPLES / "data" / "forced-pitch.csv").read_text().splitlines()
    fields = lines[10].split(",")
    fields[1] = "NaN"
    lines[10] = ",".join(fields)
    bad = tmp_path / "nan.csv"
    bad.write_text("\n".join(lines) + "\n")
    same_message(dynstab.fit_forced, str(bad), dict(axis="pitch"), "fit", "forced", bad, "--axis", "pitch")


def test_unknown_options_wrong_types_and_non_finite_numbers_are_errors():
    with pytest.raises(dynstab.DynstabError, match="unknown option 'sped'"):
        dynstab.modes("navion", sped=60)
    with pytest.raises(dynstab.DynstabError):
        dynstab.modes("navion", speed="fast")
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(dynstab.DynstabError, match="finite"):
            dynstab.trim("navion", speed=bad)
    with pytest.raises(dynstab.DynstabError, match="unknown command"):
        dynstab.run("mode", {"aircraft": "navion"})


HOSTILE = [None, -1, 0, 1e308, -1e308, "", "x", "0,0,0", [], [""], {}, True, 10**30]
FAST = ["trim", "modes", "bode", "dutch_roll", "state_space", "export_jsbsim", "fit_forced", "fit_static", "fit_free",
        "import_vspaero", "export_avl", "design_input"]


@pytest.mark.parametrize("command", FAST)
def test_no_option_value_makes_anything_but_a_result_or_a_dynstab_error(command):
    base = {"trim": "navion", "modes": "navion", "bode": "navion", "dutch_roll": "navion", "state_space": "navion",
            "export_jsbsim": "navion", "fit_forced": str(EXAMPLES / "data" / "forced-pitch.csv"),
            "fit_static": str(EXAMPLES / "data" / "static-beta.csv"),
            "fit_free": str(EXAMPLES / "data" / "free-wind-on.csv"), "import_vspaero": "x.stab", "export_avl": "uav",
            "design_input": ["elevator"]}[command]
    positional = dynstab.POSITIONAL[command]
    outcomes = {"ok": 0, "error": 0}
    for key in dynstab.defaults(command):
        if key == positional:
            continue
        for value in HOSTILE:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    dynstab.run(command, {positional: base, key: value})
                outcomes["ok"] += 1
            except dynstab.DynstabError as e:
                assert str(e) and "internal error" not in str(e), (key, value, e)
                outcomes["error"] += 1
            except BaseException as e:  # a PanicException or anything else is a defect
                pytest.fail(f"{command} {key}={value!r} raised {type(e).__name__}: {e}")
    assert outcomes["error"] > 0


def test_validity_warnings_arrive_as_validity_warning():
    with pytest.warns(dynstab.ValidityWarning) as caught:
        result = dynstab.trim("navion", speed=24)
    assert result.warnings and [str(w.message) for w in caught] == result.warnings
