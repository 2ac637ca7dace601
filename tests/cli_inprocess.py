"""Run the ``ujoint`` command in this process (fast, for tests that call it many times)."""

import contextlib
import io

from ujoint.cli import main


def run_cli(*args):
    """(exit status, stdout, stderr) of ``ujoint ARGS`` run in-process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as exc:  # argparse
            code = exc.code
    return code, out.getvalue(), err.getvalue()
