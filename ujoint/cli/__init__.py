"""The ``ujoint`` command line.

Every user error (bad case file, bad argument, a solver that fails) ends in one line on
stderr and exit status 2; ``--json`` prints exactly one JSON document on stdout.
"""

from __future__ import annotations

import os
import sys
import warnings

from ..errors import UjointError
from .parser import build_parser  # noqa: F401


def _configure_sweeps(args):
    """Config file, then the command's flags; the CLI caches by default. A named scheduler
    is contacted now, and the cache folder checked writable, so that an address that does
    not answer or a bad folder fails before any work."""
    from .. import config, sweep

    from_file = config.read_config()
    settings = {"cache": True, **from_file}
    if getattr(args, "workers", None):
        settings["workers"] = args.workers
    if getattr(args, "scheduler", None):
        settings["scheduler"] = args.scheduler
    if getattr(args, "no_cache", False):
        settings["cache"] = False
    if getattr(args, "cache_dir", None):
        settings["cache_dir"] = args.cache_dir
    if getattr(args, "quiet", False):
        settings["progress"] = False
    config.configure(**settings)
    cfg = config.current()
    if cfg.cache and hasattr(args, "cache_dir"):  # a command that sweeps: its cache folder
        from ..cache import resolve_dir

        # named as the user set it: the flag, the config file, else $UJOINT_CACHE_DIR
        what = ("--cache-dir" if getattr(args, "cache_dir", None) else
                f"cache_dir in {config.config_path()}" if from_file.get("cache_dir") else
                "cache_dir setting")
        resolve_dir(cfg.cache_dir, what)
    if cfg.scheduler:
        sweep.dask_client(cfg.scheduler, cfg.connect_timeout)


def main(argv=None) -> int:
    """Run ``ujoint ARGS`` and return the exit status. A reader that closes the pipe early
    (``ujoint ... --json | head -1``) ends the command quietly with status 1, the handling
    Python's documentation gives for SIGPIPE: stdout is flushed here, so that a closed pipe
    raises inside this handler rather than at interpreter exit ("Exception ignored ...
    BrokenPipeError")."""
    import matplotlib

    matplotlib.use("Agg")  # files only; the library leaves the user's backend alone
    try:
        try:
            return _main(argv)
        finally:
            sys.stdout.flush()
    except BrokenPipeError:
        _discard_stdout()
        return 1


def _discard_stdout():
    """Point stdout's file descriptor at the null device, so that Python's last flush of
    what is still buffered does not fail a second time."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a file (a test's StringIO)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, fd)
    os.close(devnull)


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    from .. import config

    previous = config.current()
    with warnings.catch_warnings():
        _one_line_warnings()
        try:
            _check_output_dirs(args)
            _configure_sweeps(args)
            args.func(args)
        except UjointError as exc:
            sys.stderr.write(f"ujoint: error: {exc}\n")
            return 2
        except KeyboardInterrupt:
            sys.stderr.write("ujoint: interrupted; finished chunks are cached, run the same "
                             "command again to resume\n")
            return 130
        finally:
            config._restore(previous)
    return 0


# argparse dests of folders a command writes into, and how errors name them
_OUTPUT_DIRS = {"out": "--out"}


def _check_output_dirs(args):
    """Every folder the command will write (``--out``) must be, or be creatable as, a
    writable folder: checked before any work, so that a typo costs a second, not a sweep.
    (The cache folder is checked in :func:`_configure_sweeps`, where it is known.)"""
    from ..paths import check_writable_dir

    for dest, flag in _OUTPUT_DIRS.items():
        if getattr(args, dest, None) is not None:
            check_writable_dir(getattr(args, dest), flag)


def _one_line_warnings():
    """Inside ``catch_warnings``: warnings meant for the user (a suspicious case, a cache
    that cannot be written) print as ``ujoint: warning: ...``, one line, no file and line
    of the code; every other warning keeps Python's format."""
    from ..errors import USER_WARNINGS

    default = warnings.showwarning
    # numerical warnings (overflow, invalid value) of numpy, scipy and the models come from
    # a solve that our own checks then refuse in one line, or from one they accept; printed,
    # they would only put a traceback-like line before the one-line error
    warnings.filterwarnings("ignore", category=RuntimeWarning,
                            module=r"(numpy|scipy|reduced_models|multibody)(\.|$)")
    for category in USER_WARNINGS:
        warnings.simplefilter("default", category)

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, USER_WARNINGS):
            text = " ".join(str(message).split())
            (file or sys.stderr).write(f"ujoint: warning: {text}\n")
        else:
            default(message, category, filename, lineno, file, line)
    warnings.showwarning = show


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
