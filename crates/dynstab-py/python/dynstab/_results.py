"""Result objects: a command's document with typed attributes, its text, arrays and files.

Every result has ``.to_dict()`` (the CLI's ``--json`` document, value for value), ``repr()``
(the CLI's text table), ``.notes``, ``.warnings``, ``.files`` (name -> text of the files the
command makes) and attribute access to the document's keys: ``result.trim.alpha`` is the
document's ``trim.alpha``; JSON numbers arrive as ``float``/``int``, objects as
:class:`Document`, lists as lists. Commands with series add numpy arrays (simulate, bode,
state_space) and modes give complex eigenvalues.
"""

from __future__ import annotations

import copy
import json
from typing import Any, Dict, Iterator, List, Optional

import numpy as np

from ._native import write_file


class Document:
    """A read-only view of a JSON object: keys as attributes (``d.speed``) and items (``d["speed"]``)."""

    __slots__ = ("_data",)

    def __init__(self, data: Dict[str, Any]):
        object.__setattr__(self, "_data", data)

    def __getattr__(self, name: str) -> Any:
        try:
            return _wrap(self._data[name])
        except KeyError:
            raise AttributeError(
                f"no '{name}' in this document (it has: {', '.join(sorted(self._data))})"
            ) from None

    def __getitem__(self, name: str) -> Any:
        return _wrap(self._data[name])

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("dynstab results are read-only")

    def __contains__(self, name: object) -> bool:
        return name in self._data

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def keys(self):
        return self._data.keys()

    def to_dict(self) -> Dict[str, Any]:
        """A deep copy of the JSON object as plain dicts and lists."""
        return copy.deepcopy(self._data)

    def __dir__(self) -> List[str]:
        return sorted(set(self._data) | {"to_dict", "keys"})

    def __repr__(self) -> str:
        return f"Document({json.dumps(self._data, indent=1)[:2000]})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Document) and self._data == other._data

    def __reduce__(self):
        return (Document, (self._data,))


def _wrap(value: Any) -> Any:
    if isinstance(value, dict):
        return Document(value)
    if isinstance(value, list):
        return [_wrap(v) for v in value]
    return value


class Result:
    """What a dynstab command returns (see the module documentation)."""

    command: str

    def __init__(self, command: str, raw: Dict[str, Any]):
        self.command = command
        self._json: str = raw["json"]
        self._data: Optional[Dict[str, Any]] = None
        self.text: str = raw["text"]
        self.notes: List[str] = list(raw["notes"])
        self.warnings: List[str] = list(raw["warnings"])
        self.files: Dict[str, str] = dict(raw["files"])
        self.written: List[str] = list(raw["written"])
        self.library_seconds: float = raw["library_seconds"]

    @property
    def document(self) -> Dict[str, Any]:
        if self._data is None:
            self._data = json.loads(self._json)
        return self._data

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's ``--json`` document for the same arguments (a fresh copy)."""
        return json.loads(self._json)

    def to_json(self) -> str:
        """The ``--json`` document as JSON text."""
        return self._json

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        data = self.document
        if isinstance(data, dict) and name in data:
            return _wrap(data[name])
        keys = ", ".join(sorted(data)) if isinstance(data, dict) else ""
        raise AttributeError(f"{type(self).__name__} has no '{name}' (document keys: {keys})")

    def __dir__(self) -> List[str]:
        keys = list(self.document) if isinstance(self.document, dict) else []
        return sorted(set(keys) | set(super().__dir__()))

    def __repr__(self) -> str:
        return self.text.rstrip("\n") if self.text else f"<dynstab {self.command} result>"

    def write(self, path: str, name: Optional[str] = None) -> None:
        """Writes the file this command makes (``files``; by ``name`` when it makes several)
        to ``path``, atomically."""
        if not self.files:
            raise ValueError(f"{self.command} makes no file to write")
        if name is None:
            if len(self.files) != 1:
                raise ValueError(f"{self.command} makes several files: name one of {sorted(self.files)}")
            name = next(iter(self.files))
        write_file(str(path), self.files[name], [])


def _complex(pair: List[float]) -> complex:
    return complex(pair[0], pair[1])


class Mode(Document):
    """One eigenmode: the document's mode with ``eigenvalue`` (a ``complex``, 1/s; the upper
    half-plane root of a pair), ``eigenvalues`` (all, complex) and ``eigenvectors`` (complex
    array, eigenvalue × state, states in ``eigenvector_states``)."""

    __slots__ = ()

    @property
    def eigenvalue(self) -> complex:
        return _complex(self._data["eigenvalues"][0])

    @property
    def eigenvalues(self) -> List[complex]:
        return [_complex(p) for p in self._data["eigenvalues"]]

    @property
    def eigenvectors(self) -> np.ndarray:
        v = np.asarray(self._data["eigenvectors"], dtype=float)
        return v[..., 0] + 1j * v[..., 1]


class ModesResult(Result):
    """``modes``: the trim, the named eigenmodes (:class:`Mode`), their approximations and
    MIL-F-8785C levels."""

    @property
    def modes(self) -> List[Mode]:
        return [Mode(m) for m in self.document["modes"]]

    def mode(self, name: str) -> Mode:
        """The mode called ``name`` (``short_period``, ``phugoid``, ``dutch_roll``, ``roll``, ``spiral``, …)."""
        for m in self.document["modes"]:
            if m["name"] == name:
                return Mode(m)
        raise KeyError(f"no mode '{name}' (modes: {[m['name'] for m in self.document['modes']]})")

    def eigenvalues(self) -> np.ndarray:
        """Every eigenvalue of every mode, complex, 1/s."""
        return np.array([e for m in self.modes for e in m.eigenvalues])


class BodeResult(Result):
    """``bode``: the transfer function and the frequency response as arrays."""

    def _column(self, key: str) -> np.ndarray:
        return np.array([p[key] for p in self.document["response"]], dtype=float)

    @property
    def omega_rad_s(self) -> np.ndarray:
        """Frequencies, rad/s."""
        return self._column("omega_rad_s")

    @property
    def magnitude(self) -> np.ndarray:
        """Magnitude, output units per input unit."""
        return self._column("magnitude")

    @property
    def magnitude_db(self) -> np.ndarray:
        """Magnitude, dB."""
        return self._column("magnitude_db")

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase, degrees (unwrapped)."""
        return self._column("phase_deg")


class Trajectory(Result):
    """``simulate``: the time history as numpy arrays — ``t`` (s, 1-D), ``columns`` and
    ``units`` (the CSV's), ``values`` (2-D float64, rows × columns) — and the run's summary
    as the document (``to_dict()`` is ``simulate --json``)."""

    def __init__(self, command: str, raw: Dict[str, Any]):
        super().__init__(command, raw)
        self.columns: List[str] = list(raw["columns"])
        self.units: List[str] = list(raw["units"])
        self.values: np.ndarray = raw["values"]

    @property
    def t(self) -> np.ndarray:
        """Time, s."""
        return self.values[:, self.columns.index("t")]

    def column(self, name: str) -> np.ndarray:
        """One column by its CSV name."""
        return self.values[:, self.columns.index(name)]

    def to_pandas(self):
        """The time history as a ``pandas.DataFrame`` (pandas is optional)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        frame = pd.DataFrame(self.values, columns=self.columns)
        frame.attrs["units"] = dict(zip(self.columns, self.units))
        return frame


class StateSpaceModel:
    """One axis set of ``state_space``: ``A, B, C, D`` (2-D float64) with ``states``,
    ``inputs``, ``outputs`` (names) and ``units``."""

    def __init__(self, name: str, data: Dict[str, Any]):
        self.name = name
        self.states: List[str] = list(data["states"])
        self.inputs: List[str] = list(data["inputs"])
        self.outputs: List[str] = list(data["outputs"])
        self.units = _wrap(data.get("units"))
        n, m, p = len(self.states), len(self.inputs), len(self.outputs)
        self.A = np.asarray(data["A"], dtype=float).reshape(n, n)
        self.B = np.asarray(data["B"], dtype=float).reshape(n, m)
        self.C = np.asarray(data["C"], dtype=float).reshape(p, n)
        self.D = np.asarray(data["D"], dtype=float).reshape(p, m)

    def to_control(self):
        """A ``control.StateSpace`` with the state, input and output names (python-control)."""
        try:
            import control
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_control() needs python-control: pip install control") from e
        return control.ss(
            self.A, self.B, self.C, self.D,
            states=self.states, inputs=self.inputs, outputs=self.outputs, name=self.name,
        )

    def __repr__(self) -> str:
        return f"StateSpaceModel({self.name}: states {self.states}, inputs {self.inputs}, outputs {self.outputs})"


class StateSpaceResult(Result):
    """``state_space``: the longitudinal and lateral models (:class:`StateSpaceModel`)."""

    @property
    def longitudinal(self) -> StateSpaceModel:
        return StateSpaceModel("longitudinal", self.document["longitudinal"])

    @property
    def lateral(self) -> StateSpaceModel:
        return StateSpaceModel("lateral", self.document["lateral"])

    def to_control(self, axes: str = "longitudinal"):
        """``control.StateSpace`` of one axis set (``longitudinal`` or ``lateral``)."""
        return getattr(self, axes).to_control()


class DerivativesResult(Result):
    """``derivatives``: the lattice's coefficients and derivatives; with the mass and speed in
    the call, ``aircraft_toml`` and :meth:`to_aircraft` give the aircraft ``--write-aero``
    writes."""

    @property
    def aircraft_toml(self) -> Optional[str]:
        return self.files.get("aircraft.toml")

    def to_aircraft(self):
        """The aircraft of this analysis (needs ``mass=`` or the mass options, and ``speed=``)."""
        from ._model import Aircraft

        if self.aircraft_toml is None:
            raise ValueError(
                "derivatives needs the mass (mass=FILE.mass or mass_kg/ixx/iyy/izz) and speed= to make an aircraft"
            )
        return Aircraft._inline(self.aircraft_toml, self.document.get("geometry", ""))


class ReportResult(Result):
    """``report``: the report's JSON (``to_dict()``) and its HTML page (``html``)."""

    @property
    def html(self) -> str:
        return self.files["report.html"]


class StudyResult(Result):
    """``study``: the summary as the document (``to_dict()`` is ``dynstab study --json``,
    ``repr()`` its text summary) and the results table, one row per case in case order:
    ``table`` is a pandas DataFrame (real columns float64 with NaN where a case has no value,
    integer columns — ``case``, the levels — nullable ``Int64``, text columns str; units in
    ``table.attrs["units"]``), or without pandas a dict of column name → float64 array,
    ``numpy.ma.MaskedArray`` of int64 (masked where missing) or list of str. ``columns`` and
    ``units`` name the columns (the CSV's header and the plan echo's units); ``plan`` is the
    plan as run (the normalised document: paths absolute, every key the plan gave)."""

    def __init__(self, command: str, raw: Dict[str, Any]):
        super().__init__(command, raw)
        self._raw_table = list(raw["table"])
        self.columns: List[str] = [c[0] for c in self._raw_table]
        self.units: List[str] = [c[1] for c in self._raw_table]
        self.kinds: List[str] = [c[2] for c in self._raw_table]
        self._plan_json: str = raw["plan"]
        self._table: Any = None

    @property
    def plan(self) -> Dict[str, Any]:
        """The plan as run: its document with paths absolute (a fresh copy)."""
        return json.loads(self._plan_json)

    def arrays(self) -> Dict[str, Any]:
        """The table without pandas: column name → float64 array (real; NaN where missing),
        ``numpy.ma.MaskedArray`` of int64 (integer; masked where missing), list of str."""
        out: Dict[str, Any] = {}
        for name, _unit, kind, data in self._raw_table:
            if kind == "integer":
                values, mask = data
                out[name] = np.ma.MaskedArray(values, mask=mask)
            elif kind == "text":
                out[name] = list(data)
            else:
                out[name] = data
        return out

    def column(self, name: str) -> Any:
        """One column by name (as in :meth:`arrays`)."""
        if name not in self.columns:
            raise KeyError(f"no column '{name}' (columns: {', '.join(self.columns)})")
        return self.arrays()[name]

    def to_pandas(self):
        """The table as a new ``pandas.DataFrame`` (pandas is optional)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        data: Dict[str, Any] = {}
        for name, _unit, kind, values in self._raw_table:
            if kind == "integer":
                ints, mask = values
                data[name] = pd.arrays.IntegerArray(ints.copy(), mask.copy())
            elif kind == "text":
                data[name] = pd.Series(list(values), dtype=str)
            else:
                data[name] = values.copy()
        frame = pd.DataFrame(data, columns=self.columns)
        frame.attrs["units"] = dict(zip(self.columns, self.units))
        return frame

    @property
    def table(self) -> Any:
        """The results table: a pandas DataFrame, or :meth:`arrays` without pandas (built once
        and kept: copy it before editing)."""
        if self._table is None:
            try:
                self._table = self.to_pandas()
            except ImportError:
                self._table = self.arrays()
        return self._table


RESULT_TYPES = {
    "modes": ModesResult,
    "bode": BodeResult,
    "simulate": Trajectory,
    "state_space": StateSpaceResult,
    "derivatives": DerivativesResult,
    "report": ReportResult,
    "study": StudyResult,
}


def make_result(command: str, raw: Dict[str, Any]) -> Result:
    return RESULT_TYPES.get(command, Result)(command, raw)
