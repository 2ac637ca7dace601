"""On-disk cache of finished work, keyed by everything the result depends on.

A key is the SHA-256 of a canonical description of the task (:func:`fingerprint`): the
function's qualified name, the case contents (every field but the file it came from), the
model's configuration, the settings and points of the task, the package version and a
hash of the package's source files (so an edited solver never reuses an old answer).

Entries are written atomically (:func:`ujoint.paths.atomic_write`: a temporary file in
the same directory, then ``os.replace``), so a run killed at any moment leaves either a
whole entry or none. An entry that cannot be written (disk full) is reported once and the
run goes on uncached: the cache saves time, it never decides a result. Each
file carries a magic header and the SHA-256 of its payload; an entry that fails either
check, or does not unpickle to the key it was stored under, is reported, deleted and
recomputed, never trusted. Entries are pickles: the cache directory must be private to
the user (it is created with mode 0700).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import pickle
import warnings
from functools import lru_cache
from pathlib import Path

import numpy as np

from .errors import CacheWarning, InputError
from .paths import atomic_write, check_writable_dir

MAGIC = b"UJCACHE1"
_DIGEST = 32


def default_dir() -> Path:
    """``$UJOINT_CACHE_DIR``, else ``$XDG_CACHE_HOME/ujoint``, else ``~/.cache/ujoint``."""
    return _default()[0]


def _default():
    """(folder, what names it in an error)."""
    if os.environ.get("UJOINT_CACHE_DIR"):
        return Path(os.environ["UJOINT_CACHE_DIR"]), "UJOINT_CACHE_DIR"
    if os.environ.get("XDG_CACHE_HOME"):
        return (Path(os.environ["XDG_CACHE_HOME"]) / "ujoint",
                "cache folder ($XDG_CACHE_HOME/ujoint)")
    return Path.home() / ".cache" / "ujoint", "cache folder (~/.cache/ujoint)"


def resolve_dir(directory=None, what: str = "cache_dir") -> Path:
    """The cache folder to use: ``directory`` (named ``what`` in errors, e.g.
    ``--cache-dir``), else :func:`default_dir`; checked writable now
    (:func:`ujoint.paths.check_writable_dir`), so that a bad ``$UJOINT_CACHE_DIR`` fails
    in one line before a sweep rather than as an OSError after its first chunk."""
    if directory:
        return check_writable_dir(directory, what)
    path, what = _default()
    return check_writable_dir(path, what)


@lru_cache(maxsize=1)
def code_version() -> str:
    """Package version plus a hash of the source of every package of the project."""
    from . import __version__

    return f"{__version__}+{source_hash(Path(__file__).resolve().parent.parent, __version__)}"


PACKAGES = ("ujoint", "reduced_models", "multibody", "comparisons")


def source_hash(root: Path, salt: str = "") -> str:
    """Hash of every module of the project's packages under ``root``, subpackages too
    (comparisons/checks, ujoint/cli), and of the built-in cases: an edit anywhere
    invalidates the cache."""
    h = hashlib.sha256(salt.encode())
    for pkg in PACKAGES:
        for f in sorted(list((root / pkg).rglob("*.py")) + list((root / pkg).rglob("*.toml"))):
            h.update(f.relative_to(root).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def fingerprint(obj):
    """A JSON-able canonical form of ``obj`` (exact: floats as hex, arrays as bytes).

    Understands numbers, strings, None, sequences, dicts, numpy arrays, dataclasses, and
    objects whose state is their ``__dict__`` (the models). A case's ``source`` (the file
    it was read from) is left out: equal contents give equal keys.
    """
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return {"f": v.hex()} if math.isfinite(v) else {"f": repr(v)}
    if isinstance(obj, (complex, np.complexfloating)):
        return {"c": [float(obj.real).hex(), float(obj.imag).hex()]}
    if isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        return {"a": [str(a.dtype), list(a.shape), hashlib.sha256(a.tobytes()).hexdigest()]}
    if isinstance(obj, (list, tuple)):
        return [fingerprint(x) for x in obj]
    if isinstance(obj, dict):
        return {"d": sorted([str(k), fingerprint(v)] for k, v in obj.items())}
    if isinstance(obj, Path):
        return str(obj)
    kind = f"{type(obj).__module__}.{type(obj).__qualname__}"
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        state = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)
                 if f.name != "source"}
        return {"o": kind, "s": fingerprint(state)}
    if hasattr(obj, "__dict__") and not callable(obj):
        return {"o": kind, "s": fingerprint({k: v for k, v in vars(obj).items()
                                             if not k.startswith("_")})}
    if callable(obj) and hasattr(obj, "__qualname__") and "<" not in obj.__qualname__:
        return {"fn": f"{obj.__module__}.{obj.__qualname__}"}
    raise TypeError(f"cannot fingerprint a {kind} for the cache key")


def task_key(fn, *parts) -> str:
    """The cache key of ``fn(*parts)`` (hex SHA-256)."""
    doc = [code_version(), fingerprint(fn), fingerprint(list(parts))]
    return hashlib.sha256(json.dumps(doc, separators=(",", ":")).encode()).hexdigest()


_UNWRITABLE: set[str] = set()  # cache folders already warned about


class Cache:
    """A directory of entries ``<key[:2]>/<key>.pkl``."""

    def __init__(self, directory):
        self.dir = Path(directory)

    def path(self, key: str) -> Path:
        return self.dir / key[:2] / f"{key}.pkl"

    def get(self, key: str):
        """``(True, value)`` for a sound entry, ``(False, None)`` when there is none or it
        was corrupt (then it is deleted)."""
        p = self.path(key)
        try:
            blob = p.read_bytes()
        except FileNotFoundError:
            return False, None
        except OSError as exc:
            warnings.warn(f"cache entry {p} unreadable ({exc}); recomputing", CacheWarning)
            return False, None
        head = len(MAGIC) + _DIGEST
        ok = (len(blob) > head and blob[:len(MAGIC)] == MAGIC
              and hashlib.sha256(blob[head:]).digest() == blob[len(MAGIC):head])
        if ok:
            try:
                stored_key, value = pickle.loads(blob[head:])
                ok = stored_key == key
            except Exception:  # a payload that passed the digest but does not load
                ok = False
        if not ok:
            warnings.warn(f"cache entry {p} is corrupt; deleted and recomputed", CacheWarning)
            p.unlink(missing_ok=True)
            return False, None
        return True, value

    def put(self, key: str, value) -> bool:
        """Store ``value`` under ``key``; False (and one warning) when it cannot be written."""
        payload = pickle.dumps((key, value), protocol=pickle.HIGHEST_PROTOCOL)
        blob = MAGIC + hashlib.sha256(payload).digest() + payload
        p = self.path(key)
        try:
            p.parent.mkdir(parents=True, exist_ok=True, mode=0o700)
            atomic_write(p, blob, mode=0o600)
        except (OSError, InputError) as exc:
            # the value is still returned to the caller: warn (once per folder), go on
            if str(self.dir) not in _UNWRITABLE:
                _UNWRITABLE.add(str(self.dir))
                why = (str(exc) if isinstance(exc, InputError)
                       else f"{p.parent}: {exc.strerror or exc}")
                warnings.warn(f"cache {self.dir}: results are not being stored ({why}); "
                              f"the run goes on without caching", CacheWarning)
            return False
        return True

    def count(self) -> int:
        """Number of entries on disk."""
        return sum(1 for _ in self.dir.glob("??/*.pkl")) if self.dir.exists() else 0
