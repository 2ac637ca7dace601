"""Progress for sweeps and long simulations, on stderr.

On a terminal, a tqdm bar; without one (a log, CI, a pipe), a plain line at most every
:data:`LINE_EVERY` seconds with the fraction done, the time so far and an estimate of the
time left. ``--quiet`` (the sweep settings' ``progress = False``) turns both off; always off
inside sweep workers, where the parent reports.
"""

from __future__ import annotations

import sys
import time

from . import config

LINE_EVERY = 30.0  # s between two progress lines in a log


def enabled() -> bool:
    """A bar: progress on and stdout a terminal (or progress forced on)."""
    on = config.current().progress
    if on is None:
        return sys.stdout.isatty()
    return on


def lines_enabled() -> bool:
    """Plain lines: progress not turned off, and no terminal to draw a bar on."""
    return config.current().progress is None and not sys.stdout.isatty()


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


class _Null:
    """The bar's interface (tqdm's ``update``, ``set_postfix_str``, ``close``, a context
    manager), doing nothing but count."""

    n = 0

    def update(self, k=1):
        self.n += k

    def set_postfix_str(self, s="", refresh=True):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


class Lines(_Null):
    """The bar's interface, printing ``desc: 12/40 task (30 %), 1.2 min so far, about 2.8 min
    left`` at most every ``every`` seconds (the first after ``every`` seconds)."""

    def __init__(self, total, desc: str, unit: str = "task", every: float = LINE_EVERY,
                 write=None):
        self.total, self.desc, self.unit, self.every = total, desc, unit, every
        self.n = 0
        self.start = self.last = time.monotonic()
        self.write = write or (lambda s: print(s, file=sys.stderr, flush=True))

    def line(self, now: float) -> str:
        spent = now - self.start
        text = f"{self.desc}: {self.n:g}"
        if self.total:
            frac = min(self.n / self.total, 1.0)
            text += f"/{self.total:g} {self.unit} ({100 * frac:.0f} %), {_duration(spent)} so far"
            if frac > 0:
                text += f", about {_duration(spent * (1 - frac) / frac)} left"
        else:
            text += f" {self.unit}, {_duration(spent)} so far"
        return text

    def update(self, k=1):
        self.n += k
        now = time.monotonic()
        if now - self.last >= self.every:
            self.last = now
            self.write(self.line(now))


def bar(total, desc: str, unit: str = "task"):
    """A tqdm bar on a terminal, :class:`Lines` in a log, a do-nothing stand-in when
    progress is off."""
    if lines_enabled():
        return Lines(total, desc, unit)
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
