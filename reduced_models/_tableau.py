"""The Dormand-Prince 8(5,3) tableau of the fixed-step engines, from one place.

SciPy keeps it in a private module (``scipy.integrate._ivp.dop853_coefficients``) that
may move between releases; it is read here once, checked against the Runge-Kutta order
conditions up to order 5 (:func:`order_defects`, also a test), and a move or a change
fails at import with a message that says what to do, instead of wrong multipliers.
"""

from __future__ import annotations

import numpy as np

try:
    from scipy.integrate._ivp import dop853_coefficients as _dop
except ImportError as exc:  # pragma: no cover - depends on the SciPy release
    raise ImportError(
        "reduced_models: SciPy no longer has scipy.integrate._ivp.dop853_coefficients (the "
        "Dormand-Prince 8 tableau of the fixed-step Floquet engines); pin scipy to a release "
        f"that has it, or port the table ({exc})") from None

N_STAGES = _dop.N_STAGES
A = np.ascontiguousarray(_dop.A[:N_STAGES, :N_STAGES])
B = np.ascontiguousarray(_dop.B)
C = np.ascontiguousarray(_dop.C[:N_STAGES])


def order_defects(A=A, B=B, C=C) -> dict:
    """Residuals of the order conditions up to order 5 (and of c = A 1): all ~1e-16 for a
    tableau of order >= 5."""
    one = np.ones(len(B))
    Ac = A @ C
    return {
        "c = A 1": float(np.max(np.abs(A @ one - C))),
        "b.1 = 1": abs(B @ one - 1), "b.c = 1/2": abs(B @ C - 1 / 2),
        "b.c^2 = 1/3": abs(B @ C**2 - 1 / 3), "b.Ac = 1/6": abs(B @ Ac - 1 / 6),
        "b.c^3 = 1/4": abs(B @ C**3 - 1 / 4), "b.(c Ac) = 1/8": abs(B @ (C * Ac) - 1 / 8),
        "b.A c^2 = 1/12": abs(B @ (A @ C**2) - 1 / 12), "b.A A c = 1/24": abs(B @ (A @ Ac) - 1 / 24),
        "b.c^4 = 1/5": abs(B @ C**4 - 1 / 5), "b.A A A c = 1/120": abs(B @ (A @ (A @ Ac)) - 1 / 120),
    }


if max(order_defects().values()) > 1e-12:  # pragma: no cover - a changed table
    raise ImportError(f"reduced_models: SciPy's dop853 tableau fails the order conditions "
                      f"({order_defects()}); the fixed-step engines would be wrong")
