"""isd from Python: inerter–spring–damper quarter cars in closed form.

The numbers are those of the ``isd`` command (the same Rust, compiled into
``isd._isd``); this module gives them the shapes a numpy and python-control
user expects:

    >>> import isd, numpy as np
    >>> model = isd.load("specs/smith-wang-2004.json")
    >>> model.designs
    ['passive', 'parallel-inerter', 'ball-screw']
    >>> round(model.norms()["passive"]["comfort"], 6)
    1.647465

Unbounded or uncomputable quantities are ``None`` (or masked, in arrays)
with an :class:`IsdWarning` saying why, never NaN or a huge number.
"""

from __future__ import annotations

import functools
import json
import math
import os
import sys
import warnings
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _isd

__all__ = [
    "Model",
    "SpecError",
    "IsdWarning",
    "CommandError",
    "OUTPUTS",
    "MEASURES",
    "load",
    "norms_grid",
    "optimise",
    "pareto",
    "layouts",
    "limit",
]

SpecError = _isd.SpecError
"""A spec that does not validate (a ``ValueError``): ``file``, ``path`` (the
field, ``designs[1].inerter.pitch``) and ``message``, as the CLI says them."""

#: The six outputs, in the CLI's column order.
OUTPUTS = tuple(_isd.OUTPUTS)

#: The four r.m.s. measures (m/s², N, m, m/s²), in the CLI's order.
MEASURES = tuple(_isd.MEASURES)


class IsdWarning(UserWarning):
    """What an isd document warns of: a quantity unbounded or not computed
    (its value is then ``None``, or masked), a solver budget, a point of a
    front left out; the message says which and why."""


class CommandError(ValueError):
    """A request the ``isd`` command refuses (exit status 2: bad input), or
    an infeasible optimisation; ``status`` is the exit status, and
    ``document`` the JSON the command printed, when it printed one."""

    def __init__(self, message: str, status: int, document: Optional[dict] = None):
        super().__init__(message)
        self.status = status
        self.document = document

    def __reduce__(self):
        # all three arguments and any others set, so that a pool worker's
        # error reaches its parent whole
        return (type(self), (str(self), self.status, self.document), self.__dict__)


def _warn(message: str) -> None:
    """An :class:`IsdWarning` attributed to the first caller outside this
    package (the user's line, however deep the call)."""
    level, frame = 2, sys._getframe(1)  # stacklevel 2 is _warn's caller
    while frame is not None and frame.f_code.co_filename == __file__:
        level, frame = level + 1, frame.f_back
    warnings.warn(message, IsdWarning, stacklevel=level)


def _warn_all(messages: Iterable[str]) -> None:
    for m in messages:
        _warn(m)


class Model:
    """A validated spec: its vehicle, road, step and designs."""

    def __init__(self, compiled: "_isd.Model", source: str):
        self._m = compiled
        self._source = source

    def __repr__(self) -> str:
        return f"<isd.Model {self.name!r}: {len(self.designs)} designs>"

    def __reduce__(self):
        # rebuilt from the text that was validated (not the file, which may
        # have changed since): pickle, copy and deepcopy
        return (_rebuild, (self._m.text, self._source))

    @property
    def name(self) -> str:
        """The spec's name."""
        return self._m.name

    @property
    def designs(self) -> list:
        """The designs' names, in spec order."""
        return self._m.designs

    def norms(self) -> Dict[str, Dict[str, Any]]:
        """The r.m.s. measures on the spec's road, per design: ``comfort``
        (m/s²), ``tyre_load`` (N), ``travel`` (m), ``comfort_iso2631``
        (m/s²), each ``None`` where unbounded (with an
        :class:`IsdWarning`), and ``hinf``: the H∞ peak of every
        output, ``{"gain", "frequency_hz"}``. The numbers of ``isd norms``."""
        doc = json.loads(self._m.norms_json())
        _warn_all(doc["warnings"])
        return {
            d["name"]: {k: d[k] for k in MEASURES + ("hinf",)}
            for d in doc["designs"]
        }

    def peaks(self) -> Dict[str, Dict[str, Any]]:
        """The step-response peaks of ``isd step``, per design: the JSON
        document's entry for it (``peak_<output>`` and ``time_<output>``)."""
        doc = json.loads(self._m.peaks_json())
        _warn_all(doc["warnings"])
        return {d["name"]: d for d in doc["designs"]}

    def bode(self, f: Union[Sequence[float], np.ndarray]) -> Dict[str, Dict[str, Dict[str, np.ndarray]]]:
        """The frequency response per metre of road displacement on
        frequencies ``f`` (Hz): per design and output (:data:`OUTPUTS`),
        ``magnitude_db``, ``phase_deg`` (continuous along ``f``, its first
        value in (−180°, 180°], as ``isd bode`` gives it) and ``gain``
        (complex)."""
        return self._m.bode(_vector(f, "f"))

    def step(self, t: Union[Sequence[float], np.ndarray]) -> Dict[str, Dict[str, np.ndarray]]:
        """The exact response to the spec's road step at times ``t`` (s,
        ≥ 0; 0 is 0⁺), per design and output (:data:`OUTPUTS`, and
        ``tyre_force`` where the tyre is damped: ``isd step --samples``). A
        design whose response cannot be computed maps to ``None`` (with a
        warning)."""
        out = self._m.step(_vector(t, "t"))
        for name, value in list(out.items()):
            if isinstance(value, str):
                _warn(f"design {name!r}: step response not computed: {value}")
                out[name] = None
        return out

    def simulate(self, height, time=None, distance=None) -> Dict[str, Dict[str, np.ndarray]]:
        """The exact response to a road profile, linear between its points
        (``isd simulate``): ``height`` (m) at ``time`` (s) or at
        ``distance`` (m, driven at the spec's road speed), increasing; per
        design and output (:data:`OUTPUTS`, and ``tyre_force`` where the
        tyre is damped) the values just after each point, the car at rest
        in static equilibrium on the first height. A design that cannot be
        driven maps to ``None`` (with a warning); a signal that leaves the
        floating-point range is a masked array, masked there (with a
        warning)."""
        if (time is None) == (distance is None):
            raise ValueError("give time or distance (one of them)")
        if time is None:
            time = _vector(distance, "distance") / self._m.road_speed
        out = self._m.simulate(_vector(time, "time"), _vector(height, "height"))
        for name, value in list(out.items()):
            if isinstance(value, str):
                _warn(f"design {name!r}: not simulated: {value}")
                out[name] = None
                continue
            for signal, column in value.items():
                if not np.all(np.isfinite(column)):
                    _warn(f"design {name!r}: {signal} leaves the floating-point range on this road: "
                        "masked where it does")
                    value[signal] = np.ma.masked_invalid(column)
        return out

    def tf(self, design: str, output: str) -> Tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator of ``output`` per metre of road
        displacement, descending powers of s (``control.tf(num, den)``)."""
        num, den = self._m.tf(design, output)
        return np.array(num), np.array(den)

    def to_control(self, design: str, output: str):
        """The transfer function as a ``control.TransferFunction``
        (needs python-control: ``pip install control``)."""
        try:
            import control
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_control needs python-control: pip install control") from e
        return control.tf(*self.tf(design, output))


def _rebuild(text: str, source: str) -> Model:
    return Model(_isd.load_text(text, source), source)


def _plain(value, path: str):
    """``value`` with numpy scalars and arrays as Python numbers and lists,
    every number finite: a :class:`SpecError` names the first field that is
    not (as ``designs[0].spring``), which JSON could not carry."""
    if isinstance(value, Mapping):
        return {k: _plain(v, f"{path}.{k}" if path else str(k)) for k, v in value.items()}
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value.item()
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v, f"{path}[{i}]") for i, v in enumerate(list(value))]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        error = SpecError(f"<dict>: {path}: {value} is not a finite number")
        error.file, error.path, error.message = "<dict>", path, f"{value} is not a finite number"
        raise error
    return value


def _vector(x, name: str) -> np.ndarray:
    a = np.ascontiguousarray(np.asarray(x, dtype=np.float64))
    if a.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional (got shape {a.shape})")
    return a


def load(spec: Union[str, os.PathLike, Mapping[str, Any]]) -> Model:
    """A model of a spec file (a path) or of a spec given as a dict; a spec
    that does not validate raises :class:`SpecError` naming the field by
    its path (a dict is called ``<dict>`` in the message)."""
    if isinstance(spec, Mapping):
        return Model(_isd.load_text(json.dumps(_plain(spec, "")), "<dict>"), "<dict>")
    return Model(_isd.load_path(os.fspath(spec)), os.fspath(spec))


def norms_grid(
    vehicle: Mapping[str, float],
    spring,
    damper,
    inertance,
    road: Optional[Mapping[str, float]] = None,
    measures: Sequence[str] = MEASURES,
) -> Dict[str, np.ma.MaskedArray]:
    """The four r.m.s. measures of parallel spring (N/m) – damper (N·s/m) –
    inerter (kg) designs, over numpy arrays broadcast against each other:
    ``{"comfort", "tyre_load", "travel", "comfort_iso2631"}``, each a masked
    array of the broadcast shape, masked where the measure is unbounded or
    not computed (an :class:`IsdWarning` says where and why). ``measures``
    chooses which (the ISO 2631 comfort is by far the costliest: the three
    others of 10⁶ designs take a fifth of the time).

    ``vehicle``: ``sprung_mass``, ``unsprung_mass``, ``tyre_stiffness`` and
    optionally ``tyre_damping``; ``road``: ``roughness`` (m³/cycle) and
    ``speed`` (m/s), by default Smith & Wang's 5e-7 at 25 m/s. The measures
    are compiled once as exact rational functions of the three elements and
    evaluated in parallel with the GIL released."""
    allowed = {"sprung_mass", "unsprung_mass", "tyre_stiffness", "tyre_damping"}
    unknown = set(vehicle) - allowed
    if unknown:
        raise ValueError(f"vehicle: unknown keys {sorted(unknown)} (allowed: {sorted(allowed)})")
    road = dict({"roughness": 5e-7, "speed": 25.0} if road is None else road)
    unknown = set(road) - {"roughness", "speed"}
    if unknown:
        raise ValueError(f"road: unknown keys {sorted(unknown)} (allowed: roughness, speed)")
    missing = {"roughness", "speed"} - set(road)
    if missing:
        raise ValueError(f"road: missing keys {sorted(missing)} (give roughness and speed, or no road for Smith & Wang's)")
    if isinstance(measures, str):
        measures = [measures]
    k, c, b = np.broadcast_arrays(
        np.asarray(spring, dtype=np.float64),
        np.asarray(damper, dtype=np.float64),
        np.asarray(inertance, dtype=np.float64),
    )
    shape = k.shape
    flat = [np.ascontiguousarray(x).reshape(-1) for x in (k, c, b)]
    values, codes, reasons = _isd.norms_grid(
        float(vehicle["sprung_mass"]),
        float(vehicle["unsprung_mass"]),
        float(vehicle["tyre_stiffness"]),
        float(vehicle.get("tyre_damping", 0.0)),
        float(road["roughness"]),
        float(road["speed"]),
        *flat,
        list(measures),
    )
    out = {}
    for j, name in enumerate(measures):
        why = codes[:, j]
        missing = why != 0
        if missing.any():
            for code in np.unique(why[missing]):
                n = int(np.count_nonzero(why == code))
                text, infinite = reasons[code - 1] if code <= len(reasons) else ("not computed", False)
                state = "unbounded" if infinite else "not computed"
                _warn(f"{name} is {state} at {n} of {why.size} designs (masked): {text}")
        out[name] = np.ma.masked_array(values[:, j].reshape(shape), mask=missing.reshape(shape))
    return out


@functools.lru_cache(maxsize=None)
def _flags(command: str) -> Dict[str, str]:
    """The command's flags and what each takes: "switch", "value" or "repeat"."""
    return dict(_isd.flags(command))


def _static_stiffness(value):
    """``static_stiffness``: a number, or ``(min, max, n)`` with a whole ``n``."""
    if not isinstance(value, tuple):
        return value
    if len(value) != 3:
        raise ValueError(f"static_stiffness: give a number or (min, max, n) (got {value!r})")
    lo, hi, n = value
    if isinstance(n, bool) or not float(n).is_integer():
        raise ValueError(f"static_stiffness: the number of levels must be a whole number (got {n!r})")
    return f"{lo}:{hi}:{int(n)}"


def _argv(command: str, spec, options: Mapping[str, Any], extra: Sequence[str] = ()) -> list:
    """The command line of ``command`` with keyword options: ``damper=(500,
    5000)`` is ``--damper=500:5000``, a list repeats the flag,
    ``pitch_catalogue=[...]`` is comma separated, ``True`` is a bare flag,
    ``None`` and ``False`` leave it out. Every keyword must be one of the
    command's flags (a misspelt one raises ``TypeError``, even as ``None``);
    values go after ``=``, so a design named ``-soft`` is not a flag."""
    argv = [command, os.fspath(spec)]
    flags = _flags(command)
    for key, value in options.items():
        name = key.replace("_", "-")
        # --json is how this module reads the answer; --csv cannot be
        if name not in flags or name in ("json", "csv"):
            raise TypeError(
                f"{command}() got an unexpected keyword argument {key!r} "
                f"(isd {command} takes {', '.join(sorted(f.replace('-', '_') for f in set(flags) - {'json', 'csv'}))})"
            )
        kind = flags[name]
        if kind == "switch" and not isinstance(value, bool) and value is not None:
            raise TypeError(f"{command}(): {key} is a switch: give True or False (got {value!r})")
        if kind != "switch" and isinstance(value, bool) and value is not False:
            raise TypeError(f"{command}(): {key} takes a value, not {value!r}")
        if kind == "repeat" and isinstance(value, tuple):
            value = list(value)
        if name == "save-spec" and command != "limit":
            raise ValueError("save_spec writes a file: use the isd command for it")
        if value is None or value is False:
            continue
        flag = "--" + name
        if value is True:
            argv.append(flag)
        elif key in ("pitch_catalogue", "objectives", "measures", "outputs"):
            items = [value] if isinstance(value, str) else list(value)
            argv.append(f"{flag}={','.join(str(v) for v in items)}")
        elif isinstance(value, tuple):
            argv.append(f"{flag}={':'.join(str(v) for v in value)}")
        elif isinstance(value, dict):
            # objective={"comfort": 1, "tyre_load": 2}
            argv.append(f"{flag}={','.join(f'{m}:{w}' for m, w in value.items())}")
        elif isinstance(value, list):
            argv += [f"{flag}={v}" for v in value]
        else:
            argv.append(f"{flag}={value}")
    return argv + list(extra)


def _command(command: str, spec, options: Mapping[str, Any]) -> dict:
    if isinstance(spec, Mapping):
        import tempfile

        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "spec.json")
            with open(path, "w", encoding="utf-8") as f:
                json.dump(_plain(spec, ""), f)
            try:
                return _command(command, path, options)
            except CommandError as e:
                raise CommandError(str(e).replace(path, "<dict>"), e.status, e.document) from None
    status, text, message = _isd.run(_argv(command, spec, options, ["--json"]))
    doc = json.loads(text) if text.strip() else None
    if status != 0:
        raise CommandError(message.strip(), status, doc)
    _warn_all(doc.get("warnings", []))
    return doc


def optimise(spec, design: str, **options) -> dict:
    """The certified optimum of ``isd optimise SPEC --design DESIGN`` with
    the same options as keywords (``objective="comfort_iso2631"`` or
    ``{"comfort": 1, "tyre_load": 1}``, ``damper=(200, 5000)``,
    ``inertance=(0, 500)``, ``pitch=(0.005, 0.05)``, ``mass=(0.1, 3)``,
    ``pitch_catalogue=[0.01, 0.02]``, ``constraint=["tyre_load<=passive"]``,
    ``element=["parallel[2]=0:100"]``, ``reference``, ``tolerance``,
    ``max_boxes``; robust to payload: ``sprung_mass=(200, 450)``,
    ``unsprung_mass=(30, 40)``): its JSON document as a dict (``value``,
    ``lower_bound``, ``gap``, ``design``, ``solver``, …). A refused request
    or an infeasible one raises :class:`CommandError`."""
    return _command("optimise", spec, {"design": design, **options})


def pareto(spec, design: str, objectives: Sequence[str], **options) -> dict:
    """The certified front of ``isd pareto SPEC --design DESIGN
    --objectives A,B`` (``points=11`` and the bounds as in
    :func:`optimise`; robust to payload with ``sprung_mass=(200, 450)``
    and/or ``unsprung_mass=(30, 40)``, every point's measures then its
    worst cases): its JSON document as a dict (``points``: value, bound and
    design of each; ``payload``)."""
    if isinstance(objectives, str):
        objectives = objectives.split(",")
    return _command("pareto", spec, {"design": design, "objectives": list(objectives), **options})


def layouts(spec, **options) -> dict:
    """``isd layouts SPEC`` (``objective``, ``static_stiffness=(min, max,
    n)``, ``springs``, ``dampers``, ``inerters``): its JSON document."""
    if "static_stiffness" in options:
        options = {**options, "static_stiffness": _static_stiffness(options["static_stiffness"])}
    return _command("layouts", spec, options)


def limit(spec, **options) -> dict:
    """The passive limit of ``isd limit SPEC`` (``objective="tyre_load"`` or
    ``{"comfort": 1, "tyre_load": 1}``, ``static_stiffness=50000`` or
    ``(min, max, n)``, ``constraint=["travel<=0.005"]``, ``dampers``,
    ``basis``, ``degree``; the passive frontier with
    ``objectives=["comfort", "tyre_load"], points=10``): its JSON document
    as a dict — per static stiffness or frontier point (``points``) the
    limit's ``value``, the dual ``lower_bound`` no passive suspension beats
    and the ``gap``, its verified admittance in
    pole–residue form (``admittance``: ``direct``, ``poles``, ``residues``),
    its ``measures``, the ``reduced`` admittance, the best spring–damper
    (``passive``) and each design's ``captured_percent``. ``save_spec=PATH``
    writes a copy of the spec with each point's reduced admittance as a
    design, which :func:`load` and every :class:`Model` method take
    (``to_control`` too)."""
    if "static_stiffness" in options:
        options = {**options, "static_stiffness": _static_stiffness(options["static_stiffness"])}
    return _command("limit", spec, options)
