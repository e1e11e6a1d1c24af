"""OpenMDAO components over dynstab (optional: ``pip install openmdao``).

:class:`ModesComponent` is an ``om.ExplicitComponent`` whose inputs are chosen aircraft
quantities and whose outputs are the named modes' frequencies, damping ratios and time
constants, the static margin and the MIL-F-8785C levels — ``dynstab.modes`` on the edited
aircraft, partials by finite difference.

Inputs (``inputs=[...]``): ``xcg`` (fraction of the reference chord), ``speed`` (m/s),
``altitude`` (m), ``mass`` (kg), ``Ixx``, ``Iyy``, ``Izz``, ``Ixz`` (kg·m²), or any
derivative by its aircraft-file name (``Cm_alpha``, per radian; linear model only).
Outputs per mode in ``modes=[...]`` (``short_period``, ``phugoid``, ``dutch_roll``, ``roll``,
``spiral``): ``<mode>_natural_frequency_rad_s``, ``<mode>_damping_ratio``,
``<mode>_time_constant_s`` (NaN where a quantity does not apply: a real mode has no damping
ratio, an oscillatory one no time constant), ``<mode>_level`` (1–4, with a class and a
category); and ``static_margin`` (fraction of the chord, stick fixed: −Cm_α/CL_α about the
CG, Etkin & Reid eq. 2.3,17), for a linear aircraft.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional

try:
    import openmdao.api as om
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("dynstab.openmdao needs OpenMDAO: pip install openmdao") from e

import dynstab
from ._model import Aircraft

MASS_KEYS = ("mass", "Ixx", "Iyy", "Izz", "Ixz")
CONDITION_KEYS = ("speed", "altitude", "xcg")
MODE_QUANTITIES = ("natural_frequency_rad_s", "damping_ratio", "time_constant_s")


def _initial(aircraft: Aircraft, name: str) -> float:
    if name in MASS_KEYS:
        return float(aircraft.mass[name])
    if name == "xcg":
        x = aircraft.mass.get("xcg")
        return float(aircraft.reference["moment_reference"] if x is None else x)
    if name == "speed":
        return float(aircraft.condition["speed"])
    if name == "altitude":
        return float(aircraft.condition["altitude"])
    return float(aircraft.derivatives[name])


def static_margin(aircraft: Aircraft, xcg: Optional[float] = None) -> float:
    """Stick-fixed static margin h_n − h = −Cm_α/CL_α about the CG (fraction of the chord).

    The aircraft's derivatives hold about its moment reference point h_ref, so about the CG
    h: Cm_α(h) = Cm_α(h_ref) + CL_α (h − h_ref) and the margin is (h_ref − h) − Cm_α/CL_α."""
    d = aircraft.derivatives
    h_ref = float(aircraft.reference["moment_reference"])
    h = aircraft.mass.get("xcg") if xcg is None else xcg
    h = h_ref if h is None else float(h)
    return (h_ref - h) - d["Cm_alpha"] / d["CL_alpha"]


class ModesComponent(om.ExplicitComponent):
    """Modes, levels and static margin of an aircraft as functions of chosen quantities."""

    def initialize(self):
        self.options.declare("aircraft", desc="built-in name, aircraft file or dynstab.Aircraft")
        self.options.declare("inputs", types=list, default=["xcg"], desc="quantities to vary")
        self.options.declare("modes", types=list,
                             default=["short_period", "phugoid", "dutch_roll", "roll", "spiral"])
        self.options.declare("klass", default=None, allow_none=True, desc="MIL-F-8785C class (I–IV)")
        self.options.declare("category", default=None, allow_none=True, desc="flight phase (A, B, C)")
        self.options.declare("fd_step", types=float, default=1e-6, desc="relative finite-difference step")

    def setup(self):
        base = self.options["aircraft"]
        self._base = base if isinstance(base, Aircraft) else dynstab.load_aircraft(base)
        for name in self.options["inputs"]:
            self.add_input(name, val=_initial(self._base, name))
        for mode in self.options["modes"]:
            for q in MODE_QUANTITIES:
                self.add_output(f"{mode}_{q}", val=0.0)
            self.add_output(f"{mode}_level", val=0.0)
        self._has_margin = self._base.model == "linear"
        if self._has_margin:
            self.add_output("static_margin", val=0.0)

    def setup_partials(self):
        self.declare_partials("*", "*", method="fd", step=self.options["fd_step"], step_calc="rel")

    def aircraft_at(self, values: Dict[str, float]) -> tuple:
        """The edited aircraft and the request options (speed, altitude, xcg) for ``values``."""
        aircraft = self._base
        mass = {k: v for k, v in values.items() if k in MASS_KEYS}
        derivs = {k: v for k, v in values.items() if k not in MASS_KEYS and k not in CONDITION_KEYS}
        if mass:
            aircraft = aircraft.with_mass(**mass)
        if derivs:
            aircraft = aircraft.with_derivatives(**derivs)
        options = {k: v for k, v in values.items() if k in CONDITION_KEYS}
        return aircraft, options

    def compute(self, inputs, outputs):
        values = {name: float(inputs[name][0]) for name in self.options["inputs"]}
        aircraft, options = self.aircraft_at(values)
        if self.options["klass"] is not None:
            options["klass"] = self.options["klass"]
        if self.options["category"] is not None:
            options["category"] = self.options["category"]
        result = dynstab.modes(aircraft, **options)
        levels = {}
        fq = result.document.get("flying_qualities")
        if fq:
            levels = {m["mode"]: m["level"] for m in fq["modes"]}
        for mode in self.options["modes"]:
            m = result.mode(mode)
            for q in MODE_QUANTITIES:
                v = m.to_dict().get(q)
                outputs[f"{mode}_{q}"] = math.nan if v is None else v
            outputs[f"{mode}_level"] = levels.get(mode, math.nan)
        if self._has_margin:
            edited = aircraft.with_xcg(options["xcg"]) if "xcg" in options else aircraft
            outputs["static_margin"] = static_margin(edited)
