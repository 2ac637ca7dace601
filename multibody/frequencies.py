"""Natural frequencies of the multibody machine, linearized at rest (nu = 0, Gamma = 0).

Exudyn's ``ComputeODE2Eigenvalues`` projects the mass and stiffness matrices on the null
space of the constraint Jacobian (dense SVD) at the initial state. At rest that state is the
reference configuration; linearizing a spinning machine depended on the rotation
parametrization (docs/multibody.md, "Exudyn facts"), so only nu = 0 is offered.

Each mode is classified by its largest share of shaft kinetic energy: lateral in x or y
(``x-plane``, ``y-plane``), ``axial`` or ``torsion`` (see :func:`_scores_beam`). Frequencies reported are the
damped ones, ``Im s`` of the complex eigenvalues with the bearing dampers (matched to the
undamped modes), with ``damping_ratio = -Re s / |s|``, as for the reduced models.
"""

from __future__ import annotations

import numpy as np

from ujoint.errors import InputError, SolverError
from ujoint.results import FrequencyResult

from .model import ExudynModel

_EPS = 1e-7


def _scores_beam(built, v, case):
    """Kinetic-energy shares of a beam mode from its node coordinates: the first three are
    global displacements (mass rho A), the last three local rotation increments (Lie-group
    nodes; local x is the beam axis, polar inertia Jz / l). Energy, not amplitude: at an
    angled joint every lateral mode also turns the shaft about its axis (the Hooke-joint
    coupling), which carries little energy because the polar inertia is small."""
    mbs = built.mbs
    idx = [mbs.GetNodeODE2Index(n) for n in built.nodes]
    d = np.array([v[i:i + 3] for i in idx])
    spin = np.array([v[i + 3] for i in idx])
    m, jp = case.mass_per_length, case.polar_inertia_per_length
    return {"x-plane": m * np.sum(d[:, 0] ** 2), "y-plane": m * np.sum(d[:, 1] ** 2),
            "axial": m * np.sum(d[:, 2] ** 2), "torsion": jp * np.sum(spin**2)}


def _scores_rigid(built, v, case):
    """Rigid shaft: displacement of the bearing end for a small step along the eigenvector,
    through Exudyn's own output (at rest the shaft's Tait-Bryan angles are zero, so adding to
    them is a rotation to first order)."""
    import exudyn as exu

    mbs = built.mbs
    cur, ini = exu.ConfigurationType.Current, exu.ConfigurationType.Initial
    q0 = np.asarray(mbs.systemData.GetODE2Coordinates(ini))

    def end(q):
        mbs.systemData.SetODE2Coordinates(q, cur)
        return built.shaft_output(exu.OutputVariableType.Position, "end")
    d = (end(q0 + _EPS * v) - end(q0)) / _EPS
    mbs.systemData.SetODE2Coordinates(q0, cur)
    return {"x-plane": abs(d[0]), "y-plane": abs(d[1]), "axial": abs(d[2]), "torsion": 0.0}


def _classify(built, vectors, case):
    """Kind of every mode (columns of ``vectors``): the largest of its scores."""
    score = _scores_rigid if built.shaft_body is not None else _scores_beam
    kinds = []
    for j in range(vectors.shape[1]):
        sc = score(built, vectors[:, j], case)
        kinds.append(max(sc, key=sc.get))
    return kinds


def at_rest_eigen(model: ExudynModel):
    """Undamped eigenproblem of ``model`` at rest (nu = 0, Gamma = 0): ``(built, ev, vec,
    kinds)`` with the eigenvalues ``ev = omega^2`` (ascending), the eigenvectors as columns of
    ``vec`` in the system's ODE2 coordinates (constraint null space projected back) and the
    kind of every mode (:func:`_classify`). Used by :func:`natural_frequencies` and
    :mod:`.modal`."""
    import exudyn as exu

    c = model.case
    built = model.at_rest_twin().build(0.0, 0.0)
    try:
        ev, vec = exu.solver.ComputeODE2Eigenvalues(built.mbs, useSparseSolver=False)
    except Exception as exc:  # noqa: BLE001  (Exudyn raises plain exceptions)
        raise SolverError(f"{c.name}, {model.name}: eigenvalue computation failed: {exc}") from None
    ev, vec = np.asarray(ev), np.asarray(vec)
    if np.any(ev < -1e-6 * np.max(np.abs(ev))):
        raise SolverError(f"{c.name}, {model.name}: negative eigenvalue at rest "
                          f"({ev.min():.3e}); the model is unstable or mis-assembled")
    return built, ev, vec, _classify(built, vec, c)


def natural_frequencies(model: ExudynModel, nu: float = 0.0,
                        n_modes: int | None = None) -> FrequencyResult:
    """Lateral natural frequencies at rest, ascending: ``n_modes`` of them (default: all
    lateral modes up to nu_n = 20, at most 2 for the rigid shaft). The first torsion and
    axial frequencies go into ``extras``."""
    if not (np.isfinite(nu) and nu == 0.0):
        raise InputError(f"nu must be 0 for the Exudyn models (frequencies are computed at rest,"
                         f" the paper's nu_n), got {nu!r}")
    c = model.case
    built, ev, vec, kinds = at_rest_eigen(model)
    import exudyn as exu

    try:
        evc, _ = exu.solver.ComputeODE2Eigenvalues(built.mbs, computeComplexEigenvalues=True,
                                                   useAbsoluteValues=False)
    except Exception as exc:  # noqa: BLE001  (Exudyn raises plain exceptions)
        raise SolverError(f"{c.name}, {model.name}: eigenvalue computation failed: {exc}") from None
    omega = np.sqrt(np.abs(ev))
    nu_all = omega / c.omega0
    limit = 20.0
    lateral = [i for i in range(len(ev)) if kinds[i] in ("x-plane", "y-plane")
               and nu_all[i] <= limit]
    if n_modes is not None:
        if n_modes < 1:
            raise InputError(f"n_modes must be >= 1, got {n_modes!r}")
        if n_modes > len(lateral):
            raise InputError(f"n_modes = {n_modes} but {model.name} has {len(lateral)} lateral "
                             f"modes below nu_n = {limit:g}")
        lateral = lateral[:n_modes]
    s = np.asarray(evc)
    s = s[s.imag > 0]
    nu_n, zeta, found, overdamped = [], [], [], []
    for i in lateral:
        # |s| of a damped mode is its undamped frequency (exactly for one degree of freedom);
        # a mode with no oscillating eigenvalue within 5 % of it is overdamped
        j = int(np.argmin(np.abs(np.abs(s) - omega[i]))) if len(s) else -1
        if j < 0 or abs(abs(s[j]) / omega[i] - 1.0) > 0.05:
            overdamped.append({"undamped_nu_n": float(nu_all[i]), "kind": kinds[i]})
            continue
        found.append(i)
        nu_n.append(s[j].imag / c.omega0)
        zeta.append(-s[j].real / abs(s[j]))
    extras = {"kind": [kinds[i] for i in found], **model.describe(),
              **({"overdamped": overdamped} if overdamped else {})}
    for kind in ("torsion", "axial"):
        first = [nu_all[i] for i in range(len(ev)) if kinds[i] == kind]
        extras[f"{kind}_nu_n"] = float(first[0]) if first else None
    return FrequencyResult(case=c.name, model=model.name, nu=0.0, nu_n=np.array(nu_n),
                           damping_ratio=np.array(zeta), whirl=["planar"] * len(nu_n),
                           extras=extras)
