"""Growth rates measured on time responses, for any model (reduced or multibody).

Monodromy identification: for a linear system whose coefficients have period pi in tau,
snapshots ``z_k`` of any linear observation taken once per period at the same phase obey
``z_{k+1} = M z_k`` with M similar to the monodromy matrix on the excited subspace. The
observation here is the bearing-end (or mid-span) displacements and their central
differences in time (a linear function of the state too), so the method needs only the
outputs every model produces. M is fitted by least squares over all periods of a window;
its largest eigenvalue modulus is the measured spectral radius, directly comparable with
the Floquet engine's. In the small-amplitude regime the non-linear models are linear to
O(amplitude^2).

Growth is reported in e-folds per driving revolution (two coefficient periods):
``2 ln(rho)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ujoint.errors import InputError

RIGID_LIKE = ("U@1", "V@1")


@dataclass
class MeasuredGrowth:
    spectral_radius: float | None  # None: no rate was measured (``note`` says why)
    growth_per_revolution: float | None
    periods: int
    residual: float | None  # relative least-squares residual of the fitted map
    note: str = ""  # why no rate was measured (e.g. the run left the model's bounds)



def measured_growth(result, names=RIGID_LIKE, start_rev: float = 3.0) -> MeasuredGrowth:
    """Spectral radius of the one-period map fitted to ``result`` after ``start_rev``."""
    rev = result.revolutions
    per_period = int(round(np.pi / (result.tau[1] - result.tau[0])))
    if per_period < 4:
        raise InputError("measured_growth needs at least 4 samples per period pi")
    y = np.vstack([np.asarray(result.outputs[n], dtype=float) for n in names])
    dy = np.gradient(y, result.tau, axis=1)
    z = np.vstack([y, dy])
    first = int(np.searchsorted(rev, start_rev))
    idx = np.arange(first + 1, len(rev) - 1, per_period)  # interior: central differences
    if len(idx) < 2 * z.shape[0] + 2:
        raise InputError(f"measured_growth: {len(idx)} periods after revolution {start_rev}; "
                         f"need at least {2 * z.shape[0] + 2}")
    Z = z[:, idx]
    Z = Z / np.maximum(np.std(Z, axis=1, keepdims=True), 1e-300)
    X, Y = Z[:, :-1], Z[:, 1:]
    # every period weighs the same (the map is linear, so scaling a pair (x_k, x_k+1) leaves
    # it unchanged): unweighted, a response grown 150x is fitted by its last periods alone,
    # where one mode dominates and the other directions hold only the multibody model's
    # 1e-6 noise; their multipliers were then arbitrary (0.094 against 0.038 per revolution
    # for a principal zone whose envelope grows at 0.038)
    w = 1.0 / np.maximum(np.linalg.norm(X, axis=0), 1e-300)
    X, Y = X * w, Y * w
    M, *_ = np.linalg.lstsq(X.T, Y.T, rcond=1e-10)
    M = M.T
    res = float(np.linalg.norm(Y - M @ X) / np.linalg.norm(Y))
    rho = float(np.max(np.abs(np.linalg.eigvals(M))))
    return MeasuredGrowth(spectral_radius=rho, growth_per_revolution=2.0 * np.log(rho),
                          periods=len(idx), residual=res)


def envelope(result, names=RIGID_LIKE):
    """Largest |displacement| per whole driving revolution (for plots): (revolution, value)."""
    y = np.sqrt(sum(np.asarray(result.outputs[n]) ** 2 for n in names))
    rev = result.revolutions
    k = np.floor(rev).astype(int)
    edges = np.unique(k)
    edges = edges[edges < np.floor(rev[-1])]  # the last sample opens a revolution of its own
    return edges + 0.5, np.array([y[k == e].max() for e in edges])


def linear_growth_r2(result, names=RIGID_LIKE, revolutions: float = 20.0):
    """R^2 and slope of a straight line through the per-revolution peaks (:func:`envelope`)
    over the first ``revolutions``: secular (resonant) growth is linear in time."""
    rev, env = envelope(result, names)
    sel = rev < revolutions
    fit = np.polyfit(rev[sel], env[sel], 1)
    resid = env[sel] - np.polyval(fit, rev[sel])
    return float(1.0 - resid.var() / env[sel].var()), float(fit[0])
