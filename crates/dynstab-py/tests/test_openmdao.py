"""The OpenMDAO component: ScipyOptimizeDriver finds the CG at which the Navion's
short-period damping ratio is 0.6, and the CLI agrees at that CG."""

import pytest

om = pytest.importorskip("openmdao.api")

import dynstab
from dynstab.openmdao import ModesComponent, static_margin
from conftest import cli_json


@pytest.fixture(autouse=True)
def in_a_scratch_folder(tmp_path, monkeypatch):
    # OpenMDAO writes a `<name>_out` folder where it runs.
    monkeypatch.chdir(tmp_path)


def test_the_optimizer_finds_the_cg_of_a_short_period_damping_ratio_of_0_6():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem(
        "navion",
        ModesComponent(aircraft="navion", inputs=["xcg"], modes=["short_period", "phugoid"], klass="I", category="B"),
        promotes=["*"],
    )
    prob.model.add_subsystem("miss", om.ExecComp("f = (z - 0.6)**2"), promotes_inputs=[("z", "short_period_damping_ratio")])
    prob.model.add_design_var("xcg", lower=-0.5, upper=0.6)
    prob.model.add_objective("miss.f", scaler=100.0)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=1e-12, maxiter=60)
    prob.setup()
    prob.set_val("xcg", 0.25)
    prob.run_driver()
    xcg = float(prob.get_val("xcg")[0])
    zeta = float(prob.get_val("short_period_damping_ratio")[0])
    assert abs(zeta - 0.6) < 1e-4, (xcg, zeta)
    # The CLI at that CG: the same damping ratio, and the component's level is the CLI's.
    doc = cli_json("modes", "navion", "--xcg", repr(xcg), "--class", "I", "--category", "B", "--json")
    sp = next(m for m in doc["modes"] if m["name"] == "short_period")
    assert abs(sp["damping_ratio"] - 0.6) < 1e-4
    level = next(m["level"] for m in doc["flying_qualities"]["modes"] if m["mode"] == "short_period")
    assert float(prob.get_val("short_period_level")[0]) == level


def test_the_static_margin_is_minus_cm_alpha_over_cl_alpha_about_the_cg():
    navion = dynstab.load_aircraft("navion")
    d = navion.derivatives
    h_ref = navion.reference["moment_reference"]
    for xcg in (0.1, 0.25, 0.3):
        # Cm_alpha about the CG, then the definition.
        cma_cg = d["Cm_alpha"] + d["CL_alpha"] * (xcg - h_ref)
        assert abs(static_margin(navion.with_xcg(xcg)) - (-cma_cg / d["CL_alpha"])) < 1e-12
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", ModesComponent(aircraft="navion", inputs=["xcg", "Cm_q", "speed"]), promotes=["*"])
    prob.setup()
    prob.set_val("xcg", 0.3)
    prob.set_val("Cm_q", -12.0)
    prob.run_model()
    expected = dynstab.modes(navion.with_derivatives(Cm_q=-12.0), xcg=0.3)
    assert prob.get_val("short_period_damping_ratio")[0] == expected.mode("short_period").damping_ratio
    totals = prob.compute_totals(of=["short_period_damping_ratio"], wrt=["Cm_q"])
    # More pitch damping (more negative Cm_q) damps the short period more.
    assert totals["short_period_damping_ratio", "Cm_q"][0][0] < 0
