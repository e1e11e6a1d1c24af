"""Aircraft and geometries in code: immutable, picklable objects that are plain data.

An :class:`Aircraft` is the aircraft part of a command's request — a built-in name, an
aircraft file, a geometry with its mass file and flight condition, or an inline aircraft TOML
document — so it pickles as that data and a worker process rebuilds exactly the same aircraft.
Edits (:meth:`Aircraft.with_xcg`, :meth:`Aircraft.with_derivatives`, …) return a new object
holding the edited aircraft as TOML (the library's writer and reader), never changing this one.
"""

from __future__ import annotations

import json
from typing import Any, Dict, Optional

from . import _native

# The request keys that make up an aircraft input (commands::input::AircraftInput).
AIRCRAFT_KEYS = (
    "aircraft", "mass", "speed", "altitude", "cl", "density", "xcg",
    "apparent_mass", "vortex_core", "aircraft_toml",
)


class Aircraft:
    """An aircraft ready to fly (see the module documentation).

    Attributes come from the library on first use: ``name``, ``model`` (``linear``,
    ``tabular`` or ``model``), ``derivatives`` (dict, per radian, rates by b/2V and c/2V;
    linear model only), ``mass`` (kg, inertias kg·m² about the CG, body axes, ``xcg`` as a
    fraction of the chord), ``reference`` (m², m), ``condition`` (m/s, m), ``gravity`` (m/s²).
    """

    __slots__ = ("_spec", "_described")

    def __init__(self, spec: Dict[str, Any]):
        unknown = set(spec) - set(AIRCRAFT_KEYS)
        if unknown:
            raise ValueError(f"not aircraft options: {sorted(unknown)} (they are: {AIRCRAFT_KEYS})")
        object.__setattr__(self, "_spec", {k: v for k, v in spec.items() if v is not None})
        object.__setattr__(self, "_described", None)

    @classmethod
    def _inline(cls, toml: str, name: str = "") -> "Aircraft":
        return cls({"aircraft": name, "aircraft_toml": toml})

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Aircraft objects are immutable: use with_xcg/with_derivatives/with_mass")

    # Pickling: the plain-data spec, rebuilt on the other side.
    def __reduce__(self):
        return (Aircraft, (dict(self._spec),))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Aircraft) and self._spec == other._spec

    def __hash__(self) -> int:
        return hash(json.dumps(self._spec, sort_keys=True))

    @property
    def request(self) -> Dict[str, Any]:
        """The aircraft options of a command's request (what a study worker receives)."""
        return dict(self._spec)

    def _describe(self) -> Dict[str, Any]:
        if self._described is None:
            object.__setattr__(
                self, "_described", json.loads(_native.describe_aircraft(json.dumps(self._spec)))
            )
        return self._described

    @property
    def name(self) -> str:
        return self._describe()["name"]

    @property
    def model(self) -> str:
        return self._describe()["model"]

    @property
    def derivatives(self) -> Dict[str, float]:
        d = self._describe()["derivatives"]
        if d is None:
            raise ValueError(f"{self.name}: the {self.model} model has no linear derivatives")
        return dict(d)

    @property
    def mass(self) -> Dict[str, Any]:
        return dict(self._describe()["mass"])

    @property
    def reference(self) -> Dict[str, Any]:
        return dict(self._describe()["reference"])

    @property
    def condition(self) -> Dict[str, Any]:
        return dict(self._describe()["condition"])

    @property
    def gravity(self) -> float:
        return self._describe()["gravity"]

    @property
    def notes(self):
        return list(self._describe()["notes"])

    def to_toml(self) -> str:
        """The aircraft as an aircraft TOML document (linear model with simple thrust)."""
        toml = self._describe()["toml"]
        if toml is None:
            raise ValueError(f"{self.name}: a {self.model} aircraft cannot be written as TOML")
        return toml

    def _edited(self, **edit: Any) -> "Aircraft":
        toml = _native.edited_aircraft_toml(json.dumps(self._spec), json.dumps(edit))
        return Aircraft._inline(toml, self._spec.get("aircraft", ""))

    def with_xcg(self, xcg: float) -> "Aircraft":
        """The aircraft with its CG at ``xcg`` (fraction of the reference chord aft of its
        leading edge; aerodynamic moments are transferred to it, mass and inertia unchanged)."""
        if self._spec.get("aircraft_toml") is None and self._spec.get("mass") is None:
            # A named aircraft keeps its name: the request is the CLI's `--xcg`.
            return Aircraft({**self._spec, "xcg": float(xcg)})
        return self._edited(xcg=float(xcg))

    def with_derivatives(self, **derivatives: float) -> "Aircraft":
        """The aircraft with these derivatives (aircraft-file names: ``Cm_alpha=-1.2``, per
        radian; linear model only)."""
        return self._edited(derivatives={k: float(v) for k, v in derivatives.items()})

    def with_mass(self, mass: Optional[float] = None, Ixx: Optional[float] = None,
                  Iyy: Optional[float] = None, Izz: Optional[float] = None,
                  Ixz: Optional[float] = None) -> "Aircraft":
        """The aircraft with a new mass (kg) and/or inertias (kg·m² about the CG, body axes)."""
        edit = {k: float(v) for k, v in
                dict(mass=mass, Ixx=Ixx, Iyy=Iyy, Izz=Izz, Ixz=Ixz).items() if v is not None}
        return self._edited(**edit)

    def at(self, speed: Optional[float] = None, altitude: Optional[float] = None) -> "Aircraft":
        """The aircraft with another reference speed (m/s) and/or altitude (m)."""
        spec = dict(self._spec)
        if speed is not None:
            spec["speed"] = float(speed)
        if altitude is not None:
            spec["altitude"] = float(altitude)
        return Aircraft(spec)

    def __repr__(self) -> str:
        shown = {k: (v if k != "aircraft_toml" else f"<{len(v)} chars of TOML>") for k, v in self._spec.items()}
        return f"Aircraft({shown})"


class Geometry:
    """A geometry (AVL ``.avl``, geometry TOML or built-in name) — by its name or path, which
    is what pickles. ``name``, ``area`` (m²), ``chord``, ``span`` (m), ``moment_point`` (m),
    ``mach``, ``surfaces``, ``bodies`` come from the file."""

    __slots__ = ("_source", "_described")

    def __init__(self, source: str):
        object.__setattr__(self, "_source", str(source))
        object.__setattr__(self, "_described", json.loads(_native.describe_geometry(str(source))))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Geometry objects are immutable")

    def __reduce__(self):
        return (Geometry, (self._source,))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Geometry) and self._source == other._source

    def __hash__(self) -> int:
        return hash(self._source)

    @property
    def source(self) -> str:
        return self._source

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self._described[name]
        except KeyError:
            raise AttributeError(name) from None

    def __fspath__(self) -> str:
        return self._source

    def __repr__(self) -> str:
        return f"Geometry({self._source!r}: {self._described['name']}, surfaces {self._described['surfaces']})"


def load_aircraft(name_or_path: str) -> Aircraft:
    """A built-in aircraft (``dynstab.builtins()``) or an aircraft TOML file; checked now."""
    a = Aircraft({"aircraft": str(name_or_path)})
    a._describe()
    return a


def load_geometry(name_or_path: str) -> Geometry:
    """A geometry: an AVL ``.avl`` file, a dynstab geometry ``.toml`` or a built-in geometry."""
    return Geometry(str(name_or_path))


def aircraft_from_geometry(geometry, mass, speed: Optional[float] = None, *,
                           airspeed: Optional[float] = None, **options: Any) -> Aircraft:
    """The aircraft of a geometry and an AVL mass file, trimmed by the vortex lattice at
    ``speed`` (m/s; ``airspeed`` is accepted as its other name) or ``cl=``; other options as
    the CLI's (``altitude``, ``density``, ``xcg``, ``apparent_mass``, ``vortex_core``)."""
    if airspeed is not None:
        if speed is not None:
            raise ValueError("give speed or airspeed, not both")
        speed = airspeed
    source = geometry.source if isinstance(geometry, Geometry) else str(geometry)
    spec = {"aircraft": source, "mass": str(mass), "speed": speed, **options}
    a = Aircraft(spec)
    a._describe()
    return a
