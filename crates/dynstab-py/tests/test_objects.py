"""Aircraft and geometry objects: loaded, edited, immutable and picklable as plain data."""

import pickle

import pytest

import dynstab
from conftest import EXAMPLES, cli_json, without_timings


def test_load_aircraft_gives_the_file_s_numbers():
    navion = dynstab.load_aircraft("navion")
    assert navion.name == "navion" and navion.model == "linear"
    text = (EXAMPLES / "navion.toml").read_text()
    assert f"Cm_alpha = {navion.derivatives['Cm_alpha']}" in text.replace("  ", " ")
    assert navion.mass["mass"] > 0 and navion.condition["speed"] > 50
    assert dynstab.load_aircraft("f16").model in ("model", "tabular")


def test_an_object_flies_as_its_name_does_and_with_xcg_is_the_cli_s_xcg():
    navion = dynstab.load_aircraft("navion")
    assert dynstab.modes(navion).to_dict() == dynstab.modes("navion").to_dict()
    moved = navion.with_xcg(0.2)
    assert without_timings(dynstab.modes(moved).to_dict()) == without_timings(cli_json("modes", "navion", "--xcg", "0.2", "--json"))
    assert navion.request == {"aircraft": "navion"}, "with_xcg returns a new object"


def test_with_derivatives_changes_exactly_those_and_to_toml_reads_back(tmp_path):
    navion = dynstab.load_aircraft("navion")
    stiffer = navion.with_derivatives(Cm_alpha=-1.5, Cn_beta=0.1)
    d0, d1 = navion.derivatives, stiffer.derivatives
    assert d1["Cm_alpha"] == -1.5 and d1["Cn_beta"] == 0.1
    assert {k: v for k, v in d1.items() if k not in ("Cm_alpha", "Cn_beta")} == \
        {k: v for k, v in d0.items() if k not in ("Cm_alpha", "Cn_beta")}
    path = tmp_path / "stiffer.toml"
    path.write_text(stiffer.to_toml())
    # The CLI flying the written file gives the object's modes.
    assert without_timings(dynstab.modes(stiffer).to_dict())["modes"] == \
        without_timings(cli_json("modes", path, "--json"))["modes"]
    with pytest.raises(dynstab.DynstabError, match="unknown derivative 'Cm_alfa'"):
        navion.with_derivatives(Cm_alfa=1.0)
    with pytest.raises(dynstab.DynstabError, match="linear model only"):
        dynstab.load_aircraft("f16").with_derivatives(Cm_q=-5.0)


def test_objects_are_immutable_and_pickle_round_trip():
    navion = dynstab.load_aircraft("navion").with_derivatives(Cm_q=-10.0)
    with pytest.raises(AttributeError):
        navion.name = "other"
    again = pickle.loads(pickle.dumps(navion))
    assert again == navion and again.derivatives == navion.derivatives
    geometry = dynstab.load_geometry(str(EXAMPLES / "uav.avl"))
    g2 = pickle.loads(pickle.dumps(geometry))
    assert g2 == geometry and g2.surfaces == geometry.surfaces and g2.area == geometry.area
    result = dynstab.modes(navion)
    assert pickle.loads(pickle.dumps(result.trim)) == result.trim


def test_aircraft_from_geometry_is_the_cli_s_geometry_aircraft():
    uav = dynstab.aircraft_from_geometry(EXAMPLES / "uav.avl", mass=EXAMPLES / "uav.mass", airspeed=18)
    assert uav.model == "linear" and uav.derivatives["CL_alpha"] > 3
    ours = without_timings(dynstab.modes(uav).to_dict())
    theirs = without_timings(cli_json("modes", EXAMPLES / "uav.avl", "--mass", EXAMPLES / "uav.mass", "--speed", "18", "--json"))
    assert ours == theirs
    geometry = dynstab.load_geometry(EXAMPLES / "uav.avl")
    assert geometry.area > 0 and geometry.span > 0 and len(geometry.surfaces) >= 2


def test_derivatives_to_aircraft_is_the_write_aero_file(tmp_path):
    result = dynstab.derivatives("uav", mass_kg=12, ixx=1.1, iyy=1.6, izz=2.5, speed=25,
                                 write_aero=tmp_path / "uav.toml")
    assert (tmp_path / "uav.toml").read_text() == result.aircraft_toml
    aircraft = result.to_aircraft()
    assert without_timings(dynstab.modes(aircraft).to_dict())["modes"] == \
        without_timings(cli_json("modes", tmp_path / "uav.toml", "--json"))["modes"]
