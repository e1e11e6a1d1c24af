"""OpenMDAO: the CG at which the Navion's short-period damping ratio is 0.6.

    python examples/python/openmdao_cg.py
"""

import openmdao.api as om

from dynstab.openmdao import ModesComponent

prob = om.Problem(reports=False)
prob.model.add_subsystem(
    "navion",
    ModesComponent(aircraft="navion", inputs=["xcg"], modes=["short_period", "phugoid"], klass="I", category="B"),
    promotes=["*"],
)
prob.model.add_subsystem("miss", om.ExecComp("f = (z - 0.6)**2"), promotes_inputs=[("z", "short_period_damping_ratio")])
prob.model.add_design_var("xcg", lower=-0.5, upper=0.6)
prob.model.add_objective("miss.f", scaler=100.0)
prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=1e-12, maxiter=60, disp=False)
prob.setup()
prob.set_val("xcg", 0.25)
prob.run_driver()
print(f"xcg = {prob.get_val('xcg')[0]:.4f} chords: short-period zeta = {prob.get_val('short_period_damping_ratio')[0]:.5f}, "
      f"wn = {prob.get_val('short_period_natural_frequency_rad_s')[0]:.4f} rad/s, "
      f"level {int(prob.get_val('short_period_level')[0])}, static margin {prob.get_val('static_margin')[0]:.4f}")
