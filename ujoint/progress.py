"""Progress bars (tqdm on stderr) for sweeps and long simulations.

On when stdout is a terminal, unless the sweep settings say otherwise (``--quiet`` sets
them off); always off inside sweep workers, where the parent shows the bar.
"""

from __future__ import annotations

import sys

from . import config


def enabled() -> bool:
    on = config.current().progress
    if on is None:
        return sys.stdout.isatty()
    return on


class _Null:
    n = 0

    def update(self, k=1):
        self.n += k

    def set_postfix_str(self, *a, **k):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def bar(total, desc: str, unit: str = "task"):
    """A tqdm bar, or a do-nothing stand-in when progress is off."""
    if not enabled():
        return _Null()
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, leave=False,
                dynamic_ncols=True, mininterval=0.5)


class Tracker:
    """Advances a bar to a running value (e.g. simulated revolutions) at most once per
    whole unit, so calling it every time step costs a comparison."""

    def __init__(self, total, desc, unit):
        self.bar = bar(total, desc, unit)
        self.shown = 0

    def to(self, value):
        k = int(value) - self.shown
        if k > 0:
            self.bar.update(k)
            self.shown += k

    def close(self):
        self.bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
