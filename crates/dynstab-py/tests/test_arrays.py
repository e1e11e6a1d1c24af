"""Series and matrices are numpy arrays with the CLI's columns, units and numbers."""

import numpy as np
import pytest

import dynstab
from conftest import cli


def test_simulate_values_equal_the_csv_the_cli_writes(tmp_path):
    csv = tmp_path / "navion.csv"
    args = ["navion", "--input", "elevator:3211:6:1", "--duration", "12", "--output-dt", "0.05"]
    code, _, err = cli("simulate", *args, "-o", csv)
    assert code == 0, err
    traj = dynstab.simulate("navion", input=["elevator:3211:6:1"], duration=12, output_dt=0.05)
    lines = csv.read_text().splitlines()
    header = lines[0].split(",")
    assert traj.columns == header
    assert traj.values.dtype == np.float64 and traj.values.ndim == 2
    assert traj.values.shape == (len(lines) - 1, len(header)) == (241, 20)
    # The CSV prints 13 significant digits (`{:.12e}`); the arrays are the unrounded values,
    # which print to the CSV's very text (both correctly rounded).
    def rust_e(v):
        mantissa, exponent = f"{v:.12e}".split("e")
        return f"{mantissa}e{int(exponent)}"
    for row, line in zip(traj.values, lines[1:]):
        assert [rust_e(v) for v in row] == line.split(",")
    written = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    np.testing.assert_allclose(traj.values, written, rtol=5e-13, atol=0)
    assert traj.t.ndim == 1 and traj.t[0] == 0.0 and abs(traj.t[-1] - 12.0) < 1e-9
    assert len(traj.units) == len(traj.columns)


def test_to_pandas_has_the_columns_and_units():
    pd = pytest.importorskip("pandas")
    traj = dynstab.simulate("navion", input=["elevator:3211:6:1"], duration=5)
    frame = traj.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == traj.columns
    assert frame.shape == traj.values.shape
    assert frame.attrs["units"]["t"] == traj.units[traj.columns.index("t")]


def test_bode_arrays_are_the_response_points():
    r = dynstab.bode("navion", from_="elevator", to="q", points=50)
    for a in (r.omega_rad_s, r.magnitude, r.magnitude_db, r.phase_deg):
        assert a.shape == (50,) and a.dtype == np.float64
    assert np.all(np.diff(r.omega_rad_s) > 0)
    np.testing.assert_allclose(r.magnitude_db, 20 * np.log10(r.magnitude), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("aircraft", ["navion", "seed2-fighter"])
def test_python_control_eigenvalues_equal_the_modes(aircraft):
    control = pytest.importorskip("control")
    ss = dynstab.state_space(aircraft)
    modes = dynstab.modes(aircraft)
    # Each axis set's poles (python-control's own eigen-solver) against the named modes'.
    poles = np.concatenate([control.poles(ss.longitudinal.to_control()), control.poles(ss.lateral.to_control())])
    ours = modes.eigenvalues()
    # Pair every pole with the nearest mode eigenvalue; zero eigenvalues (heading, position)
    # have no mode.
    significant = poles[np.abs(poles) > 1e-9]
    assert len(significant) == len(ours), (poles, ours)
    for p in significant:
        nearest = ours[np.argmin(np.abs(ours - p))]
        assert abs(nearest - p) <= 1e-8 * max(1.0, abs(p)), (p, nearest)
    lon = ss.longitudinal
    assert lon.A.shape == (len(lon.states),) * 2 and lon.B.shape == (len(lon.states), len(lon.inputs))
    assert lon.C.shape == (len(lon.outputs), len(lon.states)) and lon.D.shape == (len(lon.outputs), len(lon.inputs))
    sys = lon.to_control()
    assert list(sys.state_labels) == lon.states and list(sys.input_labels) == lon.inputs


def test_modes_attributes_are_typed():
    r = dynstab.modes("navion", klass="I", category="B")
    sp = r.mode("short_period")
    assert isinstance(sp.eigenvalue, complex) and sp.eigenvalue.imag > 0
    assert isinstance(sp.natural_frequency_rad_s, float)
    assert abs(sp.natural_frequency_rad_s - abs(sp.eigenvalue)) < 1e-9
    assert r.modes[0].eigenvectors.dtype == np.complex128
    levels = [m.level for m in r.flying_qualities.modes]
    assert levels and all(isinstance(l, int) and 1 <= l <= 4 for l in levels)
    assert isinstance(r.trim.speed_m_s, float)
