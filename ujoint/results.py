"""Result objects shared by every model family (reduced and multibody), and the one
protocol every analysis result implements (:class:`Result`: ``to_dict``, ``save``,
``load``, ``from_dict``; :func:`load` reads any result file).

Outputs are kept in SI (angles in rad, displacements in m, torques in N m, speed ratios
dimensionless); :func:`ujoint.units.display_unit` gives the scale and unit used in reports and plots.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import InputError
from .rows import NO_VALUE, Row, ZoneInterval
from .units import display_unit

# ---------------------------------------------------------------------------------------
# The result protocol
SCHEMA = "ujoint.result/1"
NPZ_META = "__result__"  # the .npz entry that holds the JSON document
_RESERVED = ("type", "schema", "module", "fields", "provenance")
_MARKERS = ("__float__", "__complex__", "__ndarray__", "__tuple__", "__dict__", "__npz__")
_REGISTRY: dict[str, type] = {}


class Result:
    """Base of every analysis result (a dataclass subclass); subclassing registers the class
    for :func:`load` by its name.

    ``to_dict()`` is a strict JSON document (``json.dumps(d, allow_nan=False)`` works)::

        {"type": class name, "schema": "ujoint.result/1", "module": defining module,
         ...summary keys (the CLI's --json keys; a value that is not finite is null),
         "fields": {every dataclass field, losslessly encoded}}

    Only ``type``, ``schema`` and ``fields`` are read back (:meth:`from_dict`). In
    ``fields`` JSON values stand for themselves and everything else is a one-key object:

    * a float that is not finite: ``{"__float__": "nan" | "inf" | "-inf"}``;
    * a complex number: ``{"__complex__": [re, im]}`` (each part a float as above);
    * a numpy array: ``{"__ndarray__": {"dtype": "<f8", "shape": [...], "data": [...]}}``,
      ``data`` flat in C order, elements encoded as above; a complex array has the real
      parts in ``data`` and the imaginary parts in ``imag``;
    * a tuple: ``{"__tuple__": [...]}``; a dict whose only key is one of these markers:
      ``{"__dict__": {...}}``.

    ``save(path)`` writes ``.json`` (that document) or ``.npz`` (every array an entry of its
    own, named by :meth:`_npz_key`: the field name, ``out_NAME`` for a response's outputs;
    every scalar field also as a 0-d entry, readable without the document; the document, with the
    arrays as ``{"__npz__": entry}``, in the entry ``__result__``), atomically
    (:func:`ujoint.paths.atomic_write`); a file object gets the ``.npz`` bytes
    (:func:`ujoint.paths.npz_bytes`). ``Class.load(path)`` reads both; a file that is missing,
    of another schema or type, or lacks a field raises :class:`InputError` naming the file
    and the field. ``plot(...)`` exists where a figure makes sense (not on the engine's
    batch :class:`FloquetResult`).
    """

    # What produced the result (the case's digest and every setting that changes it, set by
    # the producer: :func:`ujoint.cli` through :meth:`with_provenance`); not a dataclass
    # field, so constructors and equality ignore it; saved in JSON and NPZ and read back.
    provenance: dict | None = None

    def with_provenance(self, provenance: dict):
        """This result, recording ``provenance`` (returns self)."""
        self.provenance = dict(provenance)
        return self

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        _REGISTRY[cls.__name__] = cls

    # -- hooks of a subclass
    def _view(self) -> dict:
        """The summary keys of :meth:`to_dict` (outside ``fields``)."""
        return {}

    def _npz_key(self, path: tuple) -> str:
        """The ``.npz`` entry of the array at ``path`` (field name, then dict keys or list
        indices)."""
        return ".".join(path)

    # -- the protocol
    def to_dict(self) -> dict:
        return self._document(None)

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), allow_nan=False)

    def _document(self, sink):
        view = strict_json(self._view())
        clash = set(view) & set(_RESERVED)
        if clash:
            raise ValueError(f"{type(self).__name__}: summary keys {sorted(clash)} are reserved")
        fields = {f.name: _encode(getattr(self, f.name), (f.name,), sink, self._npz_key)
                  for f in dataclasses.fields(self)}
        doc = {"type": type(self).__name__, "schema": SCHEMA, "module": type(self).__module__,
               **view, "fields": fields}
        if self.provenance is not None:
            doc["provenance"] = strict_json(self.provenance)
        return doc

    def _write_npz(self, file):
        sink: dict = {}
        doc = self._document(sink)
        for f in dataclasses.fields(self):  # scalars as 0-d entries too
            v = getattr(self, f.name)
            if isinstance(v, (str, bool, int, float, complex, np.generic)) and f.name not in sink:
                sink[f.name] = np.asarray(v)
        np.savez(file, **sink, **{NPZ_META: np.array(json.dumps(doc, allow_nan=False))})

    def save(self, path):
        """Write the result to ``path`` (``.json`` or ``.npz``, see the class docstring);
        returns the path."""
        from .paths import atomic_write, npz_bytes

        if not isinstance(path, (str, os.PathLike)):  # a file object: the .npz bytes
            self._write_npz(path)
            return path
        p = Path(path)
        suffix = p.suffix.lower()
        if suffix == ".json":
            return atomic_write(p, self.to_json())
        if suffix == ".npz":
            return atomic_write(p, npz_bytes(self._write_npz))
        raise InputError(f"{p}: a result is saved as .json or .npz, not {suffix or 'no suffix'!r}")

    @classmethod
    def from_dict(cls, d: dict, source: str = "result document"):
        """The result of a :meth:`to_dict` document (``source`` names it in errors)."""
        return cls._from_document(d, source, None)

    @classmethod
    def load(cls, path):
        """The result saved in ``path`` (``.json`` or ``.npz``): an instance of ``cls`` or of
        a registered subclass, as the file's ``type`` says."""
        doc, arrays = _read(path)
        return cls._from_document(doc, str(path), arrays)

    @classmethod
    def _from_document(cls, doc, source, arrays):
        if not isinstance(doc, dict):
            raise InputError(f"{source}: not a ujoint result (expected a JSON object)")
        if doc.get("schema") != SCHEMA:
            raise InputError(f"{source}: field 'schema' is {doc.get('schema')!r}, expected "
                             f"{SCHEMA!r}")
        name = doc.get("type")
        if not isinstance(name, str):
            raise InputError(f"{source}: field 'type' is missing or not a string")
        target = _REGISTRY.get(name)
        if target is None:
            module = doc.get("module")
            where = (f"import {module} first" if isinstance(module, str)
                     else "import the module that defines it first")
            raise InputError(f"{source}: field 'type' is {name!r}, a result class that is not "
                             f"loaded; {where}")
        if not issubclass(target, cls):
            raise InputError(f"{source}: field 'type' is {name!r}, not a {cls.__name__}")
        fields = doc.get("fields")
        if not isinstance(fields, dict):
            raise InputError(f"{source}: field 'fields' is missing or not an object")
        known = {f.name: f for f in dataclasses.fields(target)}
        unknown = sorted(set(fields) - set(known))
        if unknown:
            raise InputError(f"{source}: field 'fields.{unknown[0]}' is not a field of {name}")
        values = {}
        for fname, f in known.items():
            if fname not in fields:
                if (f.default is dataclasses.MISSING
                        and f.default_factory is dataclasses.MISSING):
                    raise InputError(f"{source}: field 'fields.{fname}' is missing")
                continue
            try:
                values[fname] = _check_type(_decode(fields[fname], f"fields.{fname}", arrays),
                                            f.type, f"fields.{fname}")
            except _Bad as exc:
                raise InputError(f"{source}: field '{exc.where}': {exc.what}") from None
        out = target(**values)
        prov = doc.get("provenance")
        if prov is not None and not isinstance(prov, dict):
            raise InputError(f"{source}: field 'provenance' is not an object")
        out.provenance = prov
        return out


def load(path) -> Result:
    """The result in ``path`` (``.json`` or ``.npz``), of the class its ``type`` names; that
    class's module must have been imported (the core imports no model package)."""
    return Result.load(path)


class _Bad(Exception):
    def __init__(self, where, what):
        super().__init__(f"{where}: {what}")
        self.where, self.what = where, what


def _read(path):
    """(document, npz arrays or None) of a result file; InputError naming the file."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such result file")
    suffix = p.suffix.lower()
    try:
        if suffix == ".json":
            return json.loads(p.read_text(encoding="utf-8")), None
        if suffix == ".npz":
            with np.load(p, allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files}
            if NPZ_META not in arrays:
                raise InputError(f"{p}: field '{NPZ_META}' is missing (not a {SCHEMA} file; "
                                 "written by an older version?)")
            return json.loads(str(arrays.pop(NPZ_META)[()])), arrays
    except InputError:
        raise
    except (OSError, ValueError, EOFError) as exc:  # unreadable, bad JSON, not a zip
        raise InputError(f"{p}: not a readable result file ({exc})") from None
    raise InputError(f"{p}: a result file is .json or .npz, not {suffix or 'no suffix'!r}")


def _float(v):
    v = float(v)
    if math.isfinite(v):
        return v
    return {"__float__": "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")}


def _floats(a):
    values = a.tolist()
    return values if np.all(np.isfinite(a)) else [_float(v) for v in values]


def _encode(x, path, sink, key, lossless=True, fallback=None):
    """``x`` as JSON: the one encoder of results. ``lossless`` (the ``fields`` of
    :class:`Result`): every value restorable, arrays into ``sink`` when given; otherwise
    (summaries, validate's results.json, :func:`strict_json`): plain JSON, arrays as lists
    and a value that is not finite as null. A complex number is ``{"__complex__": [re, im]}``
    in both. Another type goes to ``fallback`` (summaries only) or raises ``TypeError``."""
    def go(v, k):
        return _encode(v, path + (k,), sink, key, lossless, fallback)

    def num(v):
        v = float(v)
        return _float(v) if lossless else (v if math.isfinite(v) else None)

    if x is None or isinstance(x, (bool, str)):
        return x
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return num(x)
    if isinstance(x, (complex, np.complexfloating)):
        return {"__complex__": [num(x.real), num(x.imag)]}
    if isinstance(x, np.ndarray) and not lossless:
        return [go(v, str(i)) for i, v in enumerate(x.tolist())] if x.ndim else go(x.item(), "")
    if isinstance(x, np.ndarray):
        if x.dtype.kind not in "biufcU":
            raise TypeError(f"{'.'.join(path)}: cannot encode an array of dtype {x.dtype}")
        if sink is not None:
            name = key(path)
            if name in sink or name == NPZ_META:
                raise ValueError(f"{'.'.join(path)}: npz entry {name!r} used twice")
            sink[name] = x
            return {"__npz__": name}
        flat = x.ravel()
        body = {"dtype": x.dtype.str, "shape": list(x.shape)}
        if x.dtype.kind == "c":
            body.update(data=_floats(flat.real), imag=_floats(flat.imag))
        else:
            body["data"] = _floats(flat) if x.dtype.kind == "f" else flat.tolist()
        return {"__ndarray__": body}
    if isinstance(x, Row):  # a typed row: its fields (its result rebuilds it on load)
        return _encode(x.as_dict(), path, sink, key, lossless, fallback)
    if isinstance(x, tuple) and lossless:
        return {"__tuple__": [go(v, str(i)) for i, v in enumerate(x)]}
    if isinstance(x, (list, tuple)):
        return [go(v, str(i)) for i, v in enumerate(x)]
    if isinstance(x, dict):
        if not lossless:
            return {str(k): go(v, str(k)) for k, v in x.items()}
        if not all(isinstance(k, str) for k in x):
            raise TypeError(f"{'.'.join(path)}: dict keys must be strings")
        out = {k: go(v, k) for k, v in x.items()}
        return {"__dict__": out} if len(out) == 1 and next(iter(out)) in _MARKERS else out
    if fallback is not None and not lossless:
        return fallback(x)
    where = f"{'.'.join(path)}: " if path else ""
    raise TypeError(f"{where}cannot encode a {type(x).__name__}" + (
        "" if lossless else " in a result summary"))


def _decode_float(v, where):
    if isinstance(v, dict) and len(v) == 1 and "__float__" in v:
        v = v["__float__"]
        if v in ("nan", "inf", "-inf"):
            return float(v)
        raise _Bad(where, f"bad non-finite float {v!r}")
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    raise _Bad(where, f"expected a number, got {v!r}")


def _decode_array(body, where, arrays):
    try:
        dtype, shape, data = np.dtype(body["dtype"]), tuple(body["shape"]), body["data"]
    except (TypeError, KeyError, ValueError) as exc:
        raise _Bad(where, f"bad array ({exc})") from None
    if dtype.kind not in "biufcU" or not isinstance(data, list):
        raise _Bad(where, "bad array")
    try:
        if dtype.kind == "c":
            imag = body.get("imag")
            if not isinstance(imag, list) or len(imag) != len(data):
                raise _Bad(where, "a complex array needs 'imag' of the length of 'data'")
            out = np.empty(len(data), dtype=dtype)
            out.real = [_decode_float(v, where) for v in data]
            out.imag = [_decode_float(v, where) for v in imag]
        elif dtype.kind == "f":
            out = np.array([v if type(v) is float else _decode_float(v, where) for v in data],
                           dtype=dtype)
        else:
            out = np.array(data, dtype=dtype)
        return out.reshape(shape)
    except (TypeError, ValueError, OverflowError) as exc:
        raise _Bad(where, f"bad array ({exc})") from None


def _decode(x, where, arrays):
    if isinstance(x, list):
        return [_decode(v, f"{where}.{i}", arrays) for i, v in enumerate(x)]
    if not isinstance(x, dict):
        return x
    if len(x) == 1:
        (k, v), = x.items()
        if k == "__float__":
            return _decode_float(x, where)
        if k == "__complex__":
            if not (isinstance(v, list) and len(v) == 2):
                raise _Bad(where, "a complex number is [re, im]")
            return complex(_decode_float(v[0], where), _decode_float(v[1], where))
        if k == "__ndarray__":
            if not isinstance(v, dict):
                raise _Bad(where, "bad array")
            return _decode_array(v, where, arrays)
        if k == "__tuple__":
            if not isinstance(v, list):
                raise _Bad(where, "a tuple is a list")
            return tuple(_decode(e, f"{where}.{i}", arrays) for i, e in enumerate(v))
        if k == "__dict__":
            if not isinstance(v, dict):
                raise _Bad(where, "an escaped dict is an object")
            return {kk: _decode(vv, f"{where}.{kk}", arrays) for kk, vv in v.items()}
        if k == "__npz__":
            if arrays is None:
                raise _Bad(where, "an .npz entry reference outside an .npz file")
            if v not in arrays:
                raise _Bad(where, f"the .npz entry {v!r} is missing")
            return arrays[v]
    return {k: _decode(v, f"{where}.{k}", arrays) for k, v in x.items()}


def _check_type(value, annotation, where):
    """``value`` if it fits the field's annotation (as far as a file can get it wrong)."""
    t = str(annotation).replace(" ", "")
    optional = "None" in t
    if value is None and optional:
        return value
    base = t.split("|")[0]
    if "ndarray" in base:
        ok = isinstance(value, np.ndarray)
    elif base == "float":
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    elif base == "int":
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif base in ("str", "bool"):
        ok = isinstance(value, {"str": str, "bool": bool}[base])
    elif base.startswith("tuple"):  # a hand-written file may give a list
        ok = isinstance(value, (tuple, list))
        value = tuple(value) if ok else value
    elif base.startswith(("dict", "list")):
        ok = isinstance(value, dict if base.startswith("dict") else list)
    else:
        ok = True
    if not ok:
        raise _Bad(where, f"expected {t}, got {type(value).__name__}")
    return float(value) if base == "float" else value


def strict_json(x, fallback=None):
    """``x`` as strict JSON (:func:`_encode` without ``lossless``): numpy scalars and arrays
    as Python values, a value that is not finite as null, a complex number as
    ``{"__complex__": [re, im]}``. Any other type is passed to ``fallback`` (e.g. ``str``),
    or raises ``TypeError`` without one. Used by the result summaries and validate's
    results.json."""
    return _encode(x, (), None, None, lossless=False, fallback=fallback)


# ---------------------------------------------------------------------------------------
@dataclass
class ResponseResult(Result):
    """Time series of one run against the driving angle ``tau = Omega t``.

    ``outputs``: gamma, beta (rad), U@Z, V@Z (m) and, for the multibody models, the driven
    spin ratio ``spin = omega / Omega`` and the driving torque ``torque`` (N m).
    """

    case: str
    model: str
    nu: float
    gamma: float
    tau: np.ndarray
    x: np.ndarray
    outputs: dict
    settings: dict = field(default_factory=dict)

    @property
    def revolutions(self) -> np.ndarray:
        return self.tau / (2.0 * np.pi)

    def window(self, fraction: float = 0.2):
        """Boolean mask of the last ``fraction`` of the run."""
        r = self.revolutions
        return r >= r[-1] - fraction * (r[-1] - r[0])

    def amplitude(self, name: str, fraction: float = 0.2) -> float:
        """Half the peak-to-peak of output ``name`` over the last ``fraction`` of the run."""
        y = self.outputs[name][self.window(fraction)]
        return 0.5 * float(np.max(y) - np.min(y))

    def peak(self, name: str, fraction: float = 1.0) -> float:
        """Largest |output| over the last ``fraction`` of the run."""
        return float(np.max(np.abs(self.outputs[name][self.window(fraction)])))

    def mean(self, name: str, fraction: float = 0.2) -> float:
        return float(np.mean(self.outputs[name][self.window(fraction)]))

    def summary(self) -> dict:
        out = {"case": self.case, "model": self.model, "nu": self.nu, "gamma": self.gamma,
               "revolutions": float(self.revolutions[-1]), **self.settings}
        for k in self.outputs:
            scale, unit = display_unit(k)
            unit = unit.replace(" ", "")
            out[f"{k}_peak_{unit}"] = scale * self.peak(k)
            out[f"{k}_final_amplitude_{unit}"] = scale * self.amplitude(k)
            out[f"{k}_final_mean_{unit}"] = scale * self.mean(k)
        return out

    def _view(self):
        return {"case": self.case, "model": self.model, "nu": self.nu, "gamma": self.gamma}

    def _npz_key(self, path):
        if len(path) == 2 and path[0] == "outputs":  # out_NAME: one entry per output
            return f"out_{path[1]}"
        return super()._npz_key(path)

    def plot(self, names=None, ax=None):
        from .plotting import plot_response

        return plot_response(self, names=names, ax=ax)


@dataclass
class FrequencyResult(Result):
    """Natural frequencies nu_n = omega_n / Omega0 (ascending) at speed ratio ``nu``."""

    case: str
    model: str
    nu: float
    nu_n: np.ndarray
    damping_ratio: np.ndarray
    whirl: list[str]
    extras: dict = field(default_factory=dict)

    def _view(self):
        return {
            "case": self.case,
            "model": self.model,
            "nu": self.nu,
            "nu_n": [float(x) for x in self.nu_n],
            "damping_ratio": [float(x) for x in self.damping_ratio],
            "whirl": list(self.whirl),
            **self.extras,
        }

    def plot(self, ax=None):
        from .plotting import plot_frequencies

        return plot_frequencies(self, ax=ax)


@dataclass
class MultiplierResult(Result):
    """Every multiplier of one point, sorted by modulus (largest first)."""

    case: str
    model: str
    nu: float
    gamma: float
    multipliers: np.ndarray  # complex (2n,)
    growth_per_revolution: np.ndarray
    growth_per_second: np.ndarray
    mode_nu_n: np.ndarray  # nu_n of the dominant at-rest mode of each eigenvector
    mode_index: np.ndarray  # its index (0-based, ascending nu_n)
    mode_share: np.ndarray  # its share of the eigenvector's energy
    error_estimate: float
    liouville_error: float
    settings: dict
    # the lateral mode pair of each multiplier's dominant mode (-1: a torsional mode); None:
    # the at-rest modes are all lateral, pair = mode_index // 2
    mode_pair: np.ndarray | None = None

    @property
    def spectral_radius(self) -> float:
        return float(abs(self.multipliers[0]))

    def of_mode(self, index: int, per: str = "second") -> float | None:
        """Largest growth per second (``per="revolution"``: per revolution) among the
        multipliers dominated by at-rest mode ``index`` (None, the one "no value" of
        :mod:`ujoint.rows`, if none is)."""
        if per not in ("second", "revolution"):
            raise InputError(f"per must be 'second' or 'revolution', got {per!r}")
        growth = self.growth_per_second if per == "second" else self.growth_per_revolution
        sel = np.asarray(self.mode_index) == index
        return float(np.max(np.asarray(growth)[sel])) if np.any(sel) else NO_VALUE

    def of_pair(self, pair: int, per: str = "second") -> float | None:
        """Largest growth per second (or per revolution) of lateral mode pair ``pair``: the
        x- and y-plane modes of one order, ascending (at-rest modes 2 pair and 2 pair + 1
        when every mode is lateral; ``mode_pair`` where torsional modes are among them);
        None if no multiplier belongs to the pair."""
        if self.mode_pair is None:
            g = [x for x in (self.of_mode(2 * pair, per), self.of_mode(2 * pair + 1, per))
                 if x is not None]
            return max(g) if g else NO_VALUE
        growth = self.growth_per_second if per == "second" else self.growth_per_revolution
        sel = np.asarray(self.mode_pair) == pair
        return float(np.max(np.asarray(growth)[sel])) if np.any(sel) else NO_VALUE

    def plot(self, ax=None):
        from .plotting import plot_multipliers

        return plot_multipliers(self, ax=ax)

    def _view(self) -> dict:
        def num(x):  # strict JSON: null where there is no value
            return float(x) if np.isfinite(x) else None

        rows = [{"re": float(m.real), "im": float(m.imag), "modulus": float(abs(m)),
                 "growth_per_revolution": float(gr), "growth_per_second": float(gs),
                 "mode_nu_n": num(f), "mode_index": int(i) if i >= 0 else None,
                 "mode_share": num(s),
                 "mode_pair": (int(i) // 2 if i >= 0 else None) if self.mode_pair is None
                 else (int(pp) if pp >= 0 else None)}
                for m, gr, gs, f, i, s, pp in zip(
                    self.multipliers, self.growth_per_revolution, self.growth_per_second,
                    self.mode_nu_n, self.mode_index, self.mode_share,
                    np.full(len(self.multipliers), -1) if self.mode_pair is None
                    else self.mode_pair)]
        return {"case": self.case, "model": self.model, "nu": self.nu, "gamma": self.gamma,
                "spectral_radius": self.spectral_radius, "error_estimate": self.error_estimate,
                "liouville_error": self.liouville_error, "settings": self.settings,
                "multipliers": rows}


@dataclass
class ZonesResult(Result):
    """Unstable intervals in ``nu_range`` at one ``gamma`` (:class:`ujoint.rows.ZoneInterval`
    rows; see :func:`reduced_models.stability.zones` and :func:`multibody.floquet.zones`)."""

    case: str
    model: str
    gamma: float
    nu_range: tuple
    scan_step: float
    intervals: list

    def __post_init__(self):
        self.intervals = [ZoneInterval.from_mapping(iv, f"intervals[{i}]")
                          for i, iv in enumerate(self.intervals)]

    def _view(self):
        return {"case": self.case, "model": self.model, "gamma": self.gamma,
                "nu_range": list(self.nu_range), "scan_step": self.scan_step,
                "intervals": [iv.as_dict() for iv in self.intervals]}

    def plot(self, ax=None):
        from .plotting import plot_zones

        return plot_zones(self, ax=ax)
