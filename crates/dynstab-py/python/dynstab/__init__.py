"""dynstab: stability derivatives and flight dynamics, every command as a Python function.

The calling convention (docs/python.md) is the command line's:

* one function per command (``dynstab modes`` -> ``dynstab.modes``, ``fit forced`` ->
  ``fit_forced``, ``export state-space`` -> ``state_space``);
* the positional argument is the CLI's (an aircraft: a built-in name, a path, or an
  :class:`Aircraft`; a geometry; a record);
* keyword arguments are the CLI's flags with dashes as underscores, same defaults and units
  (``xcg=0.3``, ``mass="uav.mass"``, ``input=["elevator:3211:6:1"]``); a flag that is a Python
  keyword takes a trailing underscore (``from_="rudder"``), and ``class`` is ``klass``;
* flags that name an output file (``plot``, ``output``, ``write_aero``, ``loading``) write
  it, as the CLI does; every result also has the data in memory;
* each returns a result: ``.to_dict()`` is the CLI's ``--json`` document, ``repr()`` its text
  table, attributes are the document's keys, series are numpy arrays;
* :func:`run` takes a command's whole request as a dict (how study workers receive cases);
* :func:`study` runs a design study (``dynstab study PLAN.toml``) on local threads, on Dask or
  on Ray, and returns its table as a pandas DataFrame.

Units: SI and radians in documents (degrees where a flag takes degrees); body axes x forward,
y right, z down; derivatives per radian, rates nondimensional by b/2V and c/2V
(:func:`conventions`). Errors raise :class:`DynstabError` (a ``ValueError``) with the CLI's
message; validity warnings arrive as :class:`ValidityWarning` through ``warnings.warn``.
Every computation releases the GIL.
"""

from __future__ import annotations

import functools
import inspect
import json
import keyword
import math
import os
import warnings as _warnings
from typing import Any, Dict, List, Mapping, Optional, Tuple

from . import _native, _study
from ._model import Aircraft, Geometry, aircraft_from_geometry, load_aircraft, load_geometry, AIRCRAFT_KEYS
from ._results import (
    BodeResult, DerivativesResult, Document, Mode, ModesResult, ReportResult, Result,
    StateSpaceModel, StateSpaceResult, StudyResult, Trajectory, make_result,
)

__version__ = _native.__version__

DynstabError = _native.DynstabError
# Pickled by reference as dynstab.DynstabError, so an error raised on a Dask or Ray worker
# reaches the client as itself (the extension names its module `_native`).
try:
    DynstabError.__module__ = "dynstab"
except (AttributeError, TypeError):  # pragma: no cover - depends on the PyO3 version
    pass


class ValidityWarning(UserWarning):
    """A result computed outside its model's range of validity (docs/validity.md): the
    library's ``warning:`` lines."""


__all__ = [
    "DynstabError", "ValidityWarning", "Aircraft", "Geometry", "Result", "Document", "Mode",
    "ModesResult", "BodeResult", "Trajectory", "StateSpaceResult", "StateSpaceModel",
    "DerivativesResult", "ReportResult", "StudyResult", "run", "study", "defaults", "builtins", "conventions",
    "load_aircraft", "load_geometry", "aircraft_from_geometry", "COMMANDS",
    "trim", "modes", "bode", "simulate", "sweep", "dutch_roll", "derivatives", "geometry", "oscillate",
    "fit_forced", "fit_free", "fit_static", "identify", "report", "export_jsbsim", "export_avl",
    "state_space", "import_vspaero", "design_input",
]

COMMANDS: Tuple[str, ...] = tuple(_native.COMMANDS)

RESULT_NAMES = {"modes": "ModesResult", "bode": "BodeResult", "simulate": "Trajectory", "study": "StudyResult",
                "state_space": "StateSpaceResult", "derivatives": "DerivativesResult", "report": "ReportResult"}

# The positional argument of each command: the request key the CLI's positional fills.
POSITIONAL: Dict[str, str] = {
    "trim": "aircraft", "modes": "aircraft", "bode": "aircraft", "simulate": "aircraft",
    "sweep": "aircraft", "dutch_roll": "aircraft", "report": "aircraft",
    "export_jsbsim": "aircraft", "state_space": "aircraft", "derivatives": "geometry",
    "geometry": "geometry", "oscillate": "geometry", "export_avl": "geometry", "fit_forced": "data",
    "fit_free": "wind_on", "fit_static": "sweep", "import_vspaero": "file",
    "identify": "flight",
    "design_input": "controls",
}

# The flags that name output files, per command (written by the library, atomically, never
# over an input).
OUTPUTS: Dict[str, Tuple[str, ...]] = {
    "modes": ("plot",), "oscillate": ("write_aero",), "simulate": ("output", "plot"), "derivatives": ("write_aero", "loading", "plot"),
    "report": ("output",), "export_avl": ("output", "mass"), "state_space": ("output",),
    "import_vspaero": ("output",), "export_jsbsim": ("output",),
    "fit_forced": ("write_aero",), "fit_static": ("write_aero",), "identify": ("write_aero",),
}


@functools.lru_cache(maxsize=None)
def _defaults_json(command: str) -> str:
    return _native.defaults(command)


def defaults(command: str) -> Dict[str, Any]:
    """The request of ``command`` with every option at its default: the keyword arguments it
    takes (the CLI's flags with dashes as underscores)."""
    return json.loads(_defaults_json(command))


def builtins() -> List[Tuple[str, str]]:
    """The built-in aircraft: (name, description) pairs (``dynstab list``)."""
    return list(_native.builtins())


def conventions() -> str:
    """Axes, signs and units used everywhere (docs/conventions.md)."""
    return _native.conventions()


def _key(name: str) -> str:
    """A keyword argument's request key: ``klass`` -> ``class``, ``from_`` -> ``from``."""
    if name == "klass":
        return "class"
    if name.endswith("_") and keyword.iskeyword(name[:-1]):
        return name[:-1]
    return name


def _plain(value: Any, key: str) -> Any:
    """A value as JSON data: paths as strings, numpy arrays and scalars as lists and floats.
    JSON has no NaN or infinity, so a non-finite number is refused here, naming the option."""
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        raise DynstabError(f"{key}: {value} is not a finite number")
    if isinstance(value, Mapping):
        return {str(k): _plain(v, f"{key}.{k}") for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, key) for v in value]
    return value


def _request(command: str, positional: Any, options: Mapping[str, Any]) -> Tuple[Dict[str, Any], Dict[str, str]]:
    """Splits keyword arguments into the command's request and its output files."""
    request: Dict[str, Any] = {}
    outputs: Dict[str, str] = {}
    allowed_outputs = OUTPUTS.get(command, ())
    for name, value in options.items():
        key = _key(name)
        if key in allowed_outputs and value is not None:
            outputs[key] = os.fspath(value)
        else:
            request[key] = value
    if positional is not None:
        key = POSITIONAL[command]
        if key in request:
            raise TypeError(f"{command}() got the {key} both as the positional argument and as {key}=")
        request[key] = positional
    # An Aircraft object is its request options (built-in/file/geometry/inline TOML); the
    # call's own options (speed=, xcg=, …) apply on top, as the CLI's flags do.
    if isinstance(request.get("aircraft"), Aircraft):
        spec = request.pop("aircraft").request
        for k, v in spec.items():
            request.setdefault(k, v)
    for key in ("geometry", "aircraft"):
        if isinstance(request.get(key), Geometry):
            request[key] = request[key].source
    return {k: _plain(v, k) for k, v in request.items()}, outputs


def _finish(command: str, raw: Dict[str, Any], stacklevel: int) -> Result:
    result = make_result(command, raw)
    for w in result.warnings:
        _warnings.warn(w, ValidityWarning, stacklevel=stacklevel)
    return result


def run(command: str, request: Mapping[str, Any], outputs: Optional[Mapping[str, str]] = None) -> Result:
    """Runs ``command`` on a whole request: a dict of the request's keys (the CLI's flags
    with dashes as underscores; ``defaults(command)`` lists them). This is how study workers
    receive cases: plain data in, a result out. ``outputs`` maps output flags to paths."""
    if command not in COMMANDS:
        raise DynstabError(f"unknown command '{command}' (the commands: {', '.join(COMMANDS)})")
    req, outs = _request(command, None, dict(request))
    outs.update({k: os.fspath(v) for k, v in (outputs or {}).items()})
    raw = _native.run(command, json.dumps(req), json.dumps(outs))
    return _finish(command, raw, stacklevel=3)


def _python_name(key: str) -> str:
    """A request key as a keyword argument (``class`` -> ``klass``, ``from`` -> ``from_``)."""
    if key == "class":
        return "klass"
    return key + "_" if keyword.iskeyword(key) else key


def _signature(command: str) -> inspect.Signature:
    """The function's signature for help() and editors: the positional, then every option
    with its default, then the output-file options."""
    positional = POSITIONAL[command]
    params = [inspect.Parameter(positional, inspect.Parameter.POSITIONAL_ONLY)]
    for key, default in sorted(defaults(command).items()):
        if key != positional:
            params.append(inspect.Parameter(_python_name(key), inspect.Parameter.KEYWORD_ONLY, default=default))
    for key in OUTPUTS.get(command, ()):
        params.append(inspect.Parameter(key, inspect.Parameter.KEYWORD_ONLY, default=None))
    return inspect.Signature(params, return_annotation=f"dynstab.{RESULT_NAMES.get(command, 'Result')}")


def _command(command: str, doc: str):
    def call(positional: Any = None, /, **options: Any) -> Result:
        req, outs = _request(command, positional, options)
        raw = _native.run(command, json.dumps(req), json.dumps(outs))
        return _finish(command, raw, stacklevel=3)

    call.__name__ = command
    call.__qualname__ = command
    call.__signature__ = _signature(command)
    cli = "dynstab " + {"dutch_roll": "dutch-roll", "fit_forced": "fit forced",
                        "fit_free": "fit free", "fit_static": "fit static",
                        "design_input": "design-input",
                        "export_jsbsim": "export jsbsim", "export_avl": "export avl",
                        "state_space": "export state-space",
                        "import_vspaero": "import vspaero"}.get(command, command)
    outs = ", ".join(OUTPUTS.get(command, ())) or "none"
    call.__doc__ = (
        f"{doc}\n\nThe `{cli}` command: keyword arguments are its flags with dashes as underscores,\n"
        f"the same defaults and units (`dynstab help {cli.split(' ', 1)[1]}` describes each;\n"
        f"docs/python.md). Output files: {outs}. Raises DynstabError; validity warnings arrive\n"
        f"as ValidityWarning.\n"
    )
    return call


trim = _command("trim", "Steady straight flight (alpha, elevator, thrust) or a steady level turn (gamma, bank in degrees).")
modes = _command("modes", "Trim, linearize, named eigenmodes (1/s, rad/s) and MIL-F-8785C levels; returns a ModesResult.")
bode = _command("bode", "Transfer function (poles, zeros, gain) and frequency response (rad/s, dB, deg) from_= input to= output; returns a BodeResult.")
simulate = _command("simulate", "6-DOF time simulation from trim under control inputs and wind; returns a Trajectory (numpy arrays, SI and radians).")
sweep = _command("sweep", "One simulation per derivative value (param='Cm_alpha=-2,-0.02,2'), responses classified.")
dutch_roll = _command("dutch_roll", "2-DOF Dutch roll under crosswind and gusts (the V-tail UAV paper's model).")
derivatives = _command("derivatives", "Stability and control derivatives from a geometry by the vortex lattice (per radian; rates by b/2V, c/2V); returns a DerivativesResult.")
geometry = _command("geometry", "The summary of a geometry (per surface span, area, MAC, AR, sweeps, dihedral, controls; the main surface against Sref, Bref, Cref); plot= writes the three-view (.svg/.png), html= the interactive 3-D view.")
oscillate = _command("oscillate", "Forced simple-harmonic oscillation in the unsteady vortex lattice: in-phase and out-of-phase derivatives.")
fit_forced = _command("fit_forced", "Derivatives from a forced-oscillation record (a path or a mapping of column -> 1-D array).")
fit_free = _command("fit_free", "Yaw damping and stiffness from free-oscillation records (wind on, wind off; paths or mappings).")
identify = _command("identify", "Flight-test system identification: derivatives with standard errors (estimates: name -> value, standard_error) from a flight record (a path or a mapping of column -> 1-D array) and aircraft=; write_aero= writes the identified aircraft.")
design_input = _command("design_input", "Orthogonal phase-optimised multisine inputs (Morelli 2003) for flight-test identification; output= writes the simulate inputs CSV (degrees).")
fit_static = _command("fit_static", "Static derivatives from an angle sweep (a path or a mapping of column -> 1-D array).")
report = _command("report", "The whole stability report: its JSON (to_dict()) and the self-contained HTML page (.html); output= writes it.")
export_jsbsim = _command("export_jsbsim", "A JSBSim aircraft, trim and 3-2-1-1 script (English units): the files in .files; output= writes them.")
export_avl = _command("export_avl", "An AVL geometry (and mass) file of a geometry: the files in .files; output= writes it.")
state_space = _command("state_space", "A, B, C, D of the longitudinal and lateral models about trim (SI, radians); returns a StateSpaceResult.")
import_vspaero = _command("import_vspaero", "A VSPAERO derivative table as an aircraft file (dynstab's axes and signs).")


def study(
    plan: Any,
    executor: Any = None,
    *,
    output: Any = None,
    html: Any = None,
    threads: int = 0,
    shard: Any = None,
    resume: bool = False,
    chunk_size: Optional[int] = None,
) -> StudyResult:
    """A design study (``dynstab study PLAN.toml``; docs/studies.md): every case of the plan
    trimmed, linearized and graded; returns a :class:`StudyResult` — ``.table`` (a pandas
    DataFrame, or a dict of numpy arrays without pandas), ``.to_dict()`` (the CLI's
    ``--json`` summary), ``repr()`` (its text summary), ``.columns``, ``.units``, ``.plan``.

    ``plan``: a plan file (TOML; its relative paths are relative to its folder) or a dict of
    the same structure (``{"base": "navion", "class": "I", "parameter": [{"field": "xcg",
    "range": [0.1, 0.4, 4]}]}``; relative paths relative to the current folder).

    ``executor``: ``None`` runs the study in the library on ``threads`` local threads (0:
    every core). A ``dask.distributed.Client``, ``"ray"`` (the session of ``ray.init``) or a
    Ray address (``"auto"``, ``"ray://host:10001"``, initialised here if Ray is not), or a
    ``concurrent.futures.Executor``, runs it on those workers: chunks of ``chunk_size`` case
    numbers (default about 4 chunks per worker thread) travel with the plan as plain data,
    each task runs its chunk on one thread and is retried if it fails or its worker dies, and
    the rows are gathered in case order. The results are the same whatever the engine.

    ``output`` (``.csv`` or ``.parquet``, with its ``.plan.json`` echo) and ``html`` write the
    CLI's files, checked before the first case; ``shard="i/N"`` (or ``(i, N)``) runs the
    cases with number mod N = i − 1 (``dynstab study merge`` joins the tables);
    ``resume=True`` skips the cases already in ``output`` or its journal (local runs only).
    Raises DynstabError."""
    request: Dict[str, Any] = {"threads": threads, "resume": resume}
    if isinstance(plan, (str, os.PathLike)):
        request["plan"] = os.fspath(plan)
    elif isinstance(plan, Mapping):
        request["plan_document"] = _plain(dict(plan), "plan")
    else:
        raise TypeError(f"study(): plan is a path to a plan TOML or a dict of its keys, not {type(plan).__name__}")
    if output is not None:
        request["output"] = os.fspath(output)
    if html is not None:
        request["html"] = os.fspath(html)
    if isinstance(shard, tuple) and len(shard) == 2:
        shard = f"{shard[0]}/{shard[1]}"
    if shard is not None:
        request["shard"] = str(shard)
    if executor is None:
        raw = _native.run("study", json.dumps(request), "{}")
        return _finish("study", raw, stacklevel=3)
    if resume:
        raise DynstabError(
            "resume=True continues a local run (executor=None, or the CLI's --resume); on an "
            "executor a lost worker's cases are retried, and a stopped client runs the study again"
        )
    # The plan and the destinations are checked before an engine starts or a case runs.
    plan_json, count, sharding = _native.study_plan(json.dumps(request))
    engine = _study.engine(executor)
    cases = range(sharding[0] - 1, count, sharding[1]) if sharding else range(count)
    chunks = _study.chunks_of(cases, engine.slots(), chunk_size)
    rows = engine.run(plan_json, chunks) if chunks else []
    inputs = [request["plan"]] if "plan" in request else []
    raw = _native.study_finish(plan_json, list(rows), request.get("output"), request.get("html"),
                               request.get("shard"), inputs)
    return _finish("study", raw, stacklevel=3)
