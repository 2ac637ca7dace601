"""Floquet multipliers of one operating point, each named by the at-rest mode it belongs to.

:func:`multipliers` runs the Floquet engine at one point (nu, Gamma) of any linear model and
returns every multiplier sigma_j of the monodromy matrix with

* ``growth_per_revolution = 2 ln|sigma| `` (the coefficient period is pi, half a driving
  revolution) and ``growth_per_second = ln|sigma| nu Omega0 / pi``;
* the at-rest mode (nu = 0, Gamma = 0, undamped) that carries most of the energy of its
  eigenvector, ``mode_nu_n``, with that share: the eigenvector ``x = (q, q')`` at tau = 0 is
  written in the modal coordinates ``eta = V^-1 q`` of the at-rest problem, and the energy
  of mode k is ``nu_n,k^2 |eta_k|^2 + nu^2 |eta_k'|^2`` (velocities per Omega0 t).

So one bending pair's growth can be read off a point without trusting the largest
multiplier to be that pair's. Works for every model that implements
:class:`system.LinearModel`.
"""

from __future__ import annotations

import numpy as np

from ujoint.cases import check_nu
from ujoint.results import MultiplierResult  # noqa: F401  (re-exported)

from .frequencies import dominant_modes, lateral_pairs, modes_at_rest
from .stability import floquet
from .system import LinearModel


def multipliers(model: LinearModel, nu: float, gamma: float, **engine) -> MultiplierResult:
    """Floquet multipliers of ``model`` at (nu, Gamma), each with its dominant at-rest mode.
    ``engine``: options of :func:`stability.floquet` (``method`` default ``"dop853"``, the
    fixed-step reference engine). One point is cheap, so the default step is finer than a
    chart's (``h_omega`` 0.25: the Liouville check then holds at
    strongly unstable low-speed points where 0.35 misses it) and up to 400,000 steps per
    period are allowed."""
    check_nu(nu)
    # the reference engine: its monodromy matrix (whose eigenvectors name the modes) is
    # accurate to the step; the decoupled engine keeps the matrix only to ~1e-6
    n = model.n_dof
    rest = modes_at_rest(model)
    if engine.get("method") == "hill":  # exponents only: no eigenvectors at tau = 0
        r = floquet(model, [float(nu)], [float(gamma)], **engine)
        w = r.multipliers[0]
        idx, share = np.full(len(w), -1), np.full(len(w), np.nan)
        nu_n = np.append(rest[0], np.nan)  # idx -1 -> nan
    else:
        engine = {"method": "dop853", "h_omega": 0.25, "max_steps": 400_000, **engine}
        r = floquet(model, [float(nu)], [float(gamma)], keep_matrices=True, **engine)
        w, X = np.linalg.eig(r.monodromy[0])
        order = np.argsort(-np.abs(w))
        w, X = w[order], X[:, order]
        idx, share = dominant_modes(model, X, nu, rest)
        nu_n = rest[0]
    per_tau = np.log(np.abs(w)) / r.period
    omega0 = model.case.omega0
    return MultiplierResult(
        case=model.case.name, model=model.name, nu=float(nu), gamma=float(gamma),
        multipliers=w, growth_per_revolution=2.0 * np.pi * per_tau,
        growth_per_second=per_tau * nu * omega0, mode_nu_n=nu_n[idx], mode_index=idx,
        mode_share=share, error_estimate=float(r.error_estimate),
        liouville_error=float(r.liouville_error[0]),
        settings={"torque_form": getattr(model, "torque_form", None),
                  "load": getattr(model, "load", None), "n_dof": n,
                  "method": engine.get("method", "dop853"),
                  "steps_per_period": int(r.steps[0]),
                  "idealization": model.case.idealization.as_dict()},
        mode_pair=None if getattr(model, "n_base", n) == n else
        np.where(idx >= 0, lateral_pairs(model, rest)[np.maximum(idx, 0)], -1))
