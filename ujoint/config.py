"""How sweeps run: workers, scheduler, cache and progress, in one process-wide setting.

Library calls start from :data:`DEFAULT` (local processes on every core, no cache, progress
bars only on a terminal); the ``ujoint`` command turns the cache on and applies its flags.
A user config file (``$UJOINT_CONFIG``, else ``~/.config/ujoint/config.toml``) may set::

    workers = 2                          # local worker processes (default: every core)
    scheduler = "tcp://10.0.0.5:8786"    # run sweeps on this Dask cluster instead
    cache = true                         # the CLI's default
    cache_dir = "/scratch/ujoint-cache"  # default: $UJOINT_CACHE_DIR or ~/.cache/ujoint
    connect_timeout = 10                 # seconds to wait for the scheduler

Command-line flags override the file.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path

from .errors import InputError


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def memory_bytes() -> int:
    """Physical memory of this machine (bytes)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 8 << 30


def check_memory(nbytes: float, what: str, hint: str = "use a coarser grid or split the range"):
    """InputError when a result of ``nbytes`` would not fit in half of the memory."""
    limit = memory_bytes() / 2
    if nbytes > limit:
        raise InputError(f"{what} needs about {nbytes / 2**30:.1f} GiB for its results, more "
                         f"than half of this machine's memory ({2 * limit / 2**30:.0f} GiB); {hint}")


@dataclass(frozen=True)
class SweepConfig:
    workers: int | None = None      # None: every core
    scheduler: str | None = None    # a Dask scheduler address; None: local processes
    cache: bool = False
    cache_dir: str | None = None    # None: cache.default_dir()
    progress: bool | None = None    # None: only when stdout is a terminal
    connect_timeout: float = 10.0

    def check(self, where="sweep settings"):
        w = self.workers
        if w is not None and not (isinstance(w, int) and not isinstance(w, bool) and 1 <= w <= 1024):
            raise InputError(f"{where}: workers must be an integer in 1..1024, got {w!r}")
        s = self.scheduler
        if s is not None and not (isinstance(s, str) and "://" in s and len(s) > 6):
            raise InputError(f"{where}: scheduler must be an address like tcp://HOST:PORT, "
                             f"got {s!r}")
        t = self.connect_timeout
        if not (isinstance(t, (int, float)) and not isinstance(t, bool) and 0 < t <= 600):
            raise InputError(f"{where}: connect_timeout must be a number of seconds in (0, 600],"
                             f" got {t!r}")
        if not isinstance(self.cache, bool):
            raise InputError(f"{where}: cache must be true or false, got {self.cache!r}")
        if self.cache_dir is not None and not isinstance(self.cache_dir, str):
            raise InputError(f"{where}: cache_dir must be a path string, got {self.cache_dir!r}")
        return self

    @property
    def n_workers(self) -> int:
        return self.workers or available_cores()


DEFAULT = SweepConfig()
_current = DEFAULT


def current() -> SweepConfig:
    return _current


def configure(**changes) -> SweepConfig:
    """Change the process-wide sweep settings; returns the previous ones."""
    from . import options

    options.check("configure", changes, [f.name for f in dataclasses.fields(SweepConfig)])
    global _current
    previous = _current
    _current = dataclasses.replace(_current, **changes).check()
    return previous


@contextlib.contextmanager
def settings(**changes):
    """``with settings(workers=1, cache=False): ...`` restores the previous settings after."""
    previous = configure(**changes)
    try:
        yield _current
    finally:
        _restore(previous)


def _restore(previous: SweepConfig):
    global _current
    _current = previous


def config_path() -> Path:
    if os.environ.get("UJOINT_CONFIG"):
        return Path(os.environ["UJOINT_CONFIG"])
    base = os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config"
    return Path(base) / "ujoint" / "config.toml"


_KEYS = {f.name for f in dataclasses.fields(SweepConfig)} - {"progress"}


def read_config(path: Path | None = None) -> dict:
    """The settings in the user config file (``{}`` when there is none), checked."""
    path = Path(path) if path is not None else config_path()
    if not path.is_file():
        if os.environ.get("UJOINT_CONFIG"):
            raise InputError(f"{path}: config file (UJOINT_CONFIG) not found")
        return {}
    try:
        doc = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: malformed TOML ({exc})") from None
    unknown = sorted(set(doc) - _KEYS)
    if unknown:
        raise InputError(f"{path}: unknown key {unknown[0]!r}; allowed: {', '.join(sorted(_KEYS))}")
    if isinstance(doc.get("connect_timeout"), int):
        doc["connect_timeout"] = float(doc["connect_timeout"])
    dataclasses.replace(DEFAULT, **doc).check(where=str(path))
    return doc
