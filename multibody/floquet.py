"""Floquet multipliers of the multibody machine, from perturbed runs of one period.

The lateral motion of the machine in the fixed frame has period ``pi`` in ``tau = Omega t``
(the cross-piece and the round shaft are symmetric under a half turn), so its linearized
period map about the steady motion has the same multipliers as the reduced models'
monodromy matrices. :func:`period_map` measures that map:

1. **Basis.** The at-rest lateral modes (Exudyn's constrained eigenproblem,
   :func:`.frequencies.at_rest_eigen`): for ``exudyn-rigid`` its two modes (x and y plane),
   which span its whole lateral motion; for ``exudyn-beam`` its ``n_modes`` lowest lateral
   modes (:func:`.modal.lateral_modes`). The state is ``z = (q, qdot / omega)`` (m), ``q``
   the modal coordinates read from the run's physical outputs: the bearing-end position and
   velocity (rigid: two modes, two displacements, exact) or every node's (beam: the
   mass-weighted least-squares fit of :func:`.modal.modal_coordinates`).
2. **Runs.** Every run starts at ``t = 0`` from the steady rotation, the torque ramped in
   over 1/16 revolution, plus, in ``2 x 2m`` of them, one basis direction times ``+h`` or
   ``-h`` (``h = perturbation * l``; displacements along the eigenvector, composed with the
   Lie-group rotations of the beam's nodes and with the joints' velocity constraints closed
   again, :func:`.simulate.simulate`; velocities along ``omega`` times it). The state is
   read at ``t_s = 1/8`` revolution and one period later, ``t_s + pi / Omega``: reading it
   at ``t_s`` rather than at 0 lets the solver close any gap left in the start, and the map
   between two measured states does not need the start to be exact.
3. **Map.** Central differences give ``X = dz(t_s)/d delta`` and ``Y = dz(t_s + T)/d delta``
   and the period map ``M = Y X^-1``; its eigenvalues are the multipliers over one period.
   ``differences="forward"`` (the growth check's beam rows but under ``--thorough``):
   one-sided differences, ``2m + 1`` runs a map instead of ``4m + 1``; on the laboratory's
   beam the growth rates agree with the central ones to 1e-7 /s.
4. **Steady motion.** With an angled joint the base run (no perturbation) is not periodic:
   the torque through the bent joint deflects the shaft. Its periodic steady motion is
   found by shooting, Newton on ``z(t_s + T) = z(t_s)`` with the measured map, each step
   checked by a run started on it, steps longer than 0.02 l shortened (with the map
   measured again), until ``periodicity``, ``|z(t_s + T) - z(t_s)|`` against the orbit's
   size, is below 1e-6; then the map is measured again about that motion, and its
   multipliers are the result. ``orbit_m`` is the steady motion's modal displacement at
   ``t_s``. A motion that does not settle (a large forced response) is a
   :class:`SolverError`. With a straight joint the steady motion is the axis.

Error estimate: the difference of the spectral radius between the central-difference map
and the one-sided one (an upper bound of the O(h) perturbation error and the Newton noise
over ``h``); for forward differences, the size of the one-sided map's O(h) error in its
dominant multiplier, from the quadratic term along its eigenvector (:func:`_forward_error`,
2 or 4 runs; on the laboratory's beam 0.3 to 1e4 times the central-minus-forward
difference); plus, with
``step_check``, the step error from a second set of runs at 3/4 of the steps
(generalized-alpha is second order: ``|rho - rho_c| / ((4/3)^2 - 1)``).

What the map leaves out: ``exudyn-beam``'s motion outside its ``n_modes`` lateral modes
(higher bending, torsion and axial motion, which the node translations cannot all show) is
reported as ``outside``: the mass-weighted share of the perturbed node displacements at
``t_s + T`` that the basis does not fit. Torsion is quasi-static for the built-in cases
(laboratory nu_t = 38; automotive 3.6, above the 2 nu of the charts).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ujoint import options as options_
from ujoint import sweep
from ujoint.cases import check_nu
from ujoint.errors import InputError, SolverError
from ujoint.results import MultiplierResult, ZonesResult
from ujoint.rows import ZoneInterval

from . import integrator
from .frequencies import at_rest_eigen
from .modal import lateral_modes, modal_coordinates
from .model import ExudynModel
from .simulate import default_settings, simulate

SAMPLES_PER_REV = 8  # t_s = 1/8 revolution; the period pi is 4 samples later
T_S, T_END = 0.125, 0.625  # revolutions: the map is from t_s to t_s + pi / Omega
# Steps per period of the highest basis mode: at 32, generalized-alpha resolves the beam's
# second bending pair (at 8, the default step at nu = 0.02, it damped it by 0.45 /s)
STEPS_PER_MODE_PERIOD = 32
DEFAULT_PERTURBATION = 1e-5  # of the shaft length
DEFAULT_BEAM_MODES = 6
DIFFERENCES = ("central", "forward")  # the period map's difference quotients (period_map)
# The torque ramps in over 1/16 revolution, done before t_s = 1/8: a step at t = 0 fails the
# beam's first Newton step, and 1/16 revolution is still 19x the torsion period of the
# laboratory beam at nu = 0.02 (quasi-static)
RAMP_REVOLUTIONS = 1.0 / 16.0
SETTLE_TOL = 1e-6  # period residual of the steady motion, relative to its size
MAX_NEWTON = 12  # full Newton steps
SHOOTING_STEP = 0.02  # longest shooting step, as a fraction of the shaft length
# Shortened steps travel towards a large steady motion and are not Newton iterations: they
# have their own budget, a path of one shaft length (the automotive zone I centre at
# Gamma = 2e-4 is 107 mm off the axis, steps of at most 17.9 mm: 15 steps in all)
MAX_LONG_STEPS = round(1.0 / SHOOTING_STEP)


@dataclass(frozen=True)
class Basis:
    """The lateral basis of :func:`period_map`: ``vectors`` (ODE2, m), columns scaled so
    that a coordinate is a displacement in m; ``nu_n``, ``omega`` (rad/s), ``kind``,
    ``modal_mass`` (kg, for the energy shares) and the observation of a run
    (:meth:`state`)."""

    model_name: str
    nu_n: np.ndarray
    omega: np.ndarray
    kind: tuple
    modal_mass: np.ndarray
    vectors: np.ndarray
    end_matrix: np.ndarray | None  # rigid: bearing-end (x, y) displacement per coordinate
    modes: object | None  # beam: the LateralModes it came from

    @property
    def size(self) -> int:
        return len(self.nu_n)

    def state(self, run, i: int):
        """``(z, outside)`` at sample ``i`` of ``run``: the state ``(q, qdot / omega)`` and
        the node-displacement part the basis leaves out (absolute, m; 0 for rigid)."""
        if self.modes is None:
            p, v = run.raw["end"][i, 1:3], run.raw["end_v"][i, 1:3]
            q = np.linalg.solve(self.end_matrix, p)
            qd = np.linalg.solve(self.end_matrix, v)
            return np.concatenate([q, qd / self.omega]), 0.0
        o = run.outputs
        u, v = o["nodes_u"][:, i:i + 1], o["nodes_v"][:, i:i + 1]
        q = modal_coordinates(self.modes, u, v)[:, 0]
        qd = modal_coordinates(self.modes, o["nodes_du"][:, i:i + 1],
                               o["nodes_dv"][:, i:i + 1])[:, 0]
        return np.concatenate([q, qd / self.omega]), (u, v)

    def outside(self, du, dv) -> float:
        """Mass-weighted share of node displacements (du, dv) that the basis does not fit."""
        du, dv = np.ravel(du), np.ravel(dv)
        q = modal_coordinates(self.modes, du[:, None], dv[:, None])[:, 0]
        w = self.modes.weights
        ru, rv = du - self.modes.u.T @ q, dv - self.modes.v.T @ q
        total = float(np.sum(w * (du**2 + dv**2)))
        return math.sqrt(float(np.sum(w * (ru**2 + rv**2))) / total) if total > 0 else 0.0


def loaded(model: ExudynModel) -> ExudynModel:
    """The model with the map's torque ramp: the map is of the loaded machine from t_s, so
    the torque must be on by then (a copy where the model ramps otherwise)."""
    if model.ramp_revolutions == RAMP_REVOLUTIONS:
        return model
    from copy import copy

    m = copy(model)
    m.ramp_revolutions = RAMP_REVOLUTIONS
    return m


def lateral_basis(model: ExudynModel, n_modes: int | None = None) -> Basis:
    """The basis of :func:`period_map` (see the module docstring)."""
    if model.shaft == "rigid":
        if n_modes not in (None, 2):
            raise InputError(f"n_modes: exudyn-rigid has exactly 2 lateral modes, got {n_modes!r}")
        built, ev, vec, kinds = at_rest_eigen(model)
        import exudyn as exu

        mbs = built.mbs
        cur, ini = exu.ConfigurationType.Current, exu.ConfigurationType.Initial
        q0 = np.asarray(mbs.systemData.GetODE2Coordinates(ini))
        eps = 1e-7
        mbs.systemData.SetODE2Coordinates(q0, cur)
        p0 = built.shaft_output(exu.OutputVariableType.Position, "end")
        D = np.empty((2, 2))
        for j in range(2):
            mbs.systemData.SetODE2Coordinates(q0 + eps * vec[:, j], cur)
            D[:, j] = (built.shaft_output(exu.OutputVariableType.Position, "end") - p0)[:2] / eps
        mbs.systemData.SetODE2Coordinates(q0, cur)
        # scale each vector to a unit bearing-end displacement along its own largest axis
        scale = np.array([1.0 / D[np.argmax(np.abs(D[:, j])), j] for j in range(2)])
        omega = np.sqrt(np.abs(ev[:2]))
        c = model.case
        return Basis(model_name=model.name, nu_n=omega / c.omega0, omega=omega,
                     kind=tuple(kinds[:2]), modal_mass=np.full(2, c.J / c.length**2),
                     vectors=vec[:, :2] * scale, end_matrix=D * scale, modes=None)
    n = DEFAULT_BEAM_MODES if n_modes is None else n_modes
    if not (isinstance(n, (int, np.integer)) and not isinstance(n, bool) and n >= 1):
        raise InputError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    modes = lateral_modes(model, nu_max=1e9)
    if n > len(modes.nu_n):
        raise InputError(f"n_modes = {n}: {model.name} with {model.elements} elements has "
                         f"{len(modes.nu_n)} lateral modes")
    sel = slice(0, n)
    from dataclasses import replace

    modes = replace(modes, nu_n=modes.nu_n[sel], omega=modes.omega[sel], kind=modes.kind[sel],
                    order=modes.order[sel], u=modes.u[sel], v=modes.v[sel],
                    modal_mass=modes.modal_mass[sel], vectors=modes.vectors[:, sel])
    return Basis(model_name=model.name, nu_n=modes.nu_n, omega=modes.omega, kind=modes.kind,
                 modal_mass=modes.modal_mass, vectors=modes.vectors, end_matrix=None,
                 modes=modes)


def start_run(model, basis, nu, gamma, settings, start, t_end=T_END):
    """The run from the steady rotation plus ``start`` (basis coefficients, m: displacements
    along the basis vectors, velocities along ``omega`` times them) to ``t_end`` revolutions."""
    n = basis.size
    start = np.asarray(start, dtype=float)
    dq = basis.vectors @ start[:n]
    dv = basis.vectors @ (start[n:] * basis.omega)
    return simulate(model, nu, gamma, revolutions=t_end, settings=settings,
                    initial_displacement=dq if np.any(dq) else None,
                    initial_velocity=dv if np.any(dv) else None,
                    record_nodes=model.shaft == "beam")


def _run_chunk(model, basis, nu, gamma, settings, t_end, starts):
    """States ``(z(t_s), z(t_end), node displacements at t_end)`` of the runs from each
    start (basis coefficients, m): one chunk of the sweep in :func:`run_starts`."""
    out = []
    for start in starts:
        run = start_run(model, basis, nu, gamma, settings, start, t_end)
        rev = run.revolutions
        i0, i1 = (int(np.argmin(np.abs(rev - r))) for r in (T_S, t_end))
        if abs(rev[i0] - T_S) > 1e-6 or abs(rev[i1] - t_end) > 1e-6:
            raise SolverError(f"{model.name}: samples at revolutions {T_S} / {t_end} missing "
                              f"(nearest {rev[i0]:.6f} / {rev[i1]:.6f}); no result")
        z0 = basis.state(run, i0)[0]
        z1, nodes = basis.state(run, i1)
        out.append((z0, z1, nodes))
    return out


def run_starts(model, basis, nu, gamma, settings, starts, t_end=T_END):
    """:func:`_run_chunk` over ``starts`` through the sweep interface: beam runs in
    parallel and cached (chunks of 2); the rigid shaft's (0.02 s each) in one chunk."""
    chunk = len(starts) if model.shaft == "rigid" else 2
    items = [tuple(float(x) for x in st) for st in starts]
    return sweep.map(_run_chunk, items, common=(model, basis, float(nu), float(gamma),
                                                settings, float(t_end)), chunk=chunk,
                     label=f"floquet {model.name} nu={nu:g}")


def _degenerate(model, nu, gamma, name, A):
    cond = np.linalg.cond(A)
    if cond > 1e8:
        raise SolverError(f"{model.case.name}, {model.name}, nu = {nu:g}, Gamma = {gamma:g}:"
                          f" the measured start states are degenerate ({name}: condition "
                          f"{cond:.1e}); no result")


def _map(model, basis, nu, gamma, settings, h, offset=None, differences="central"):
    """(M, X, base states, perturbation error of rho, outside share, runs) about the start
    ``offset`` (basis coefficients; None: the steady rotation).

    ``central``: 4 m + 1 runs, the error from the one-sided map of the same runs (module
    docstring). ``forward``: 2 m + 1 runs, the error None: :func:`_forward_error` measures
    it with runs of its own, for the final map only."""
    n2 = 2 * basis.size
    base = np.zeros(n2) if offset is None else offset
    central = differences == "central"
    signs = (1.0, -1.0) if central else (1.0,)
    starts = [base] + [base + sign * h * e for e in np.eye(n2) for sign in signs]
    res = run_starts(model, basis, nu, gamma, settings, starts)
    b0, b1, bn = res[0]
    plus = res[1::2] if central else res[1:]
    X1 = np.column_stack([(p0 - b0) / h for p0, _, _ in plus])
    Y1 = np.column_stack([(p1 - b1) / h for _, p1, _ in plus])
    _degenerate(model, nu, gamma, "X (one-sided)", X1)
    M1 = Y1 @ np.linalg.inv(X1)
    outside = 0.0  # the perturbed runs' motion the basis does not fit
    if basis.modes is not None:
        for j in range(n2):
            pn, mn = plus[j][2], (res[2 + 2 * j][2] if central else bn)
            outside = max(outside, basis.outside(pn[0] - mn[0], pn[1] - mn[1]))
    if central:
        minus = res[2::2]
        X = np.column_stack([(p[0] - m[0]) / (2 * h) for p, m in zip(plus, minus)])
        Y = np.column_stack([(p[1] - m[1]) / (2 * h) for p, m in zip(plus, minus)])
        _degenerate(model, nu, gamma, "X", X)
        M = Y @ np.linalg.inv(X)
        return M, X, (b0, b1), abs(_radius(M) - _radius(M1)), outside, len(starts)
    return M1, X1, (b0, b1), None, outside, len(starts)


def _forward_error(model, basis, nu, gamma, settings, h, offset, base_states, M1, X1):
    """(error of rho, runs): the size, not a bound, of the one-sided map ``M1``'s O(h) error
    in its dominant multiplier, about the start ``offset`` whose base run gave ``base_states``."""
    from scipy.linalg import eig

    b0, b1 = base_states
    lam, wl, vr = eig(M1, left=True)
    i = int(np.argmax(np.abs(lam)))
    v, w = vr[:, i], wl[:, i]
    u = np.linalg.solve(X1, v)
    scale = float(np.max(np.abs(u)))
    dirs = [u.real / scale] + ([u.imag / scale] if np.linalg.norm(u.imag) > 1e-9 * scale
                               else [])
    runs = run_starts(model, basis, nu, gamma, settings,
                      [offset + sign * h * d for d in dirs for sign in (1.0, -1.0)])
    # runs at +-h along the real and imaginary parts d of u = X^-1 v; the even part of each
    # pair, (G(hd) + G(-hd) - 2 G(0)) / 2h = (h / 2) G''[d, d], is the quadratic term that
    # makes the one-sided columns' O(h) error (the odd terms cancel); its first-order effect
    # on the multiplier lambda is |w^H (qY - lambda qX)| / |w^H v| (w, v: left, right)
    err = 0.0
    for k in range(len(dirs)):
        (p0, p1, _), (m0, m1, _) = runs[2 * k], runs[2 * k + 1]
        qX, qY = (p0 + m0 - 2 * b0) / (2 * h), (p1 + m1 - 2 * b1) / (2 * h)
        err += scale * abs(np.vdot(w, qY - lam[i] * qX)) / abs(np.vdot(w, v))
    return float(err), len(runs)


def floquet_settings(model: ExudynModel, nu: float, basis: Basis):
    """:func:`.simulate.default_settings` with at least :data:`STEPS_PER_MODE_PERIOD` steps
    per period of the highest mode of ``basis`` (a multiple of 64 per revolution), and the
    integrator's spectral radius (and, if needed, more steps) chosen so that its numerical
    damping stays below 5 % of every basis mode's physical damping
    (:func:`.integrator.bounded`)."""
    st = default_settings(model, nu)
    need = STEPS_PER_MODE_PERIOD * float(np.max(basis.nu_n)) / nu
    steps = max(st.steps_per_rev, int(64 * math.ceil(need / 64)))
    rho, steps, _ = integrator.bounded(basis, model.case, nu * model.case.omega0, steps)
    return type(st)(**{**st.__dict__, "steps_per_rev": int(64 * math.ceil(steps / 64)),
                       "spectral_radius": rho})


def _periodicity(z0, z1, h):
    """Period residual of a run: |z(t_s + T) - z(t_s)| against the orbit's size (or h)."""
    return float(np.linalg.norm(z1 - z0) / max(np.linalg.norm(z0), h))


def _radius(M):
    return float(np.max(np.abs(np.linalg.eigvals(M))))


def period_map(model: ExudynModel, nu: float, gamma: float, n_modes: int | None = None,
               perturbation: float = DEFAULT_PERTURBATION, step_check: bool | None = None,
               settings=None, basis: Basis | None = None,
               differences: str = "central") -> MultiplierResult:
    """Multipliers of the multibody model at (nu, Gamma) over one period ``pi`` (see the
    module docstring), as a :class:`ujoint.results.MultiplierResult` like the reduced
    models' :func:`reduced_models.multipliers.multipliers`: growth per revolution and per
    second, the at-rest mode dominating each eigenvector, an error estimate; ``settings``
    holds the steady-motion check (``periodicity``, ``orbit_m``), ``outside`` (beam) and the
    run counts and wall time.

    ``n_modes``: beam only, the lateral modes kept (default 6); ``perturbation``: h as a
    fraction of the shaft length; ``step_check``: also the runs at 3/4 of the steps for the
    step error (default: on for exudyn-rigid, where it costs 0.2 s; off for the beam, where
    it doubles two minutes); ``settings``: :class:`.simulate.StepSettings` (default
    :func:`floquet_settings`), or a dict of its fields to change in the default (the CLI's
    ``--steps-per-rev``, ``--newton-atol``); ``differences``: ``"central"`` (4 m + 1 runs a
    map) or ``"forward"`` (2 m + 1, and 2 or 4 once for the final map's error)."""
    check_nu(nu)
    if differences not in DIFFERENCES:
        raise InputError(f"differences must be one of {', '.join(DIFFERENCES)}, got {differences!r}")
    if not (math.isfinite(gamma) and gamma >= 0):
        raise InputError(f"gamma must be finite and >= 0, got {gamma!r}")
    if not (math.isfinite(perturbation) and 1e-9 <= perturbation <= 1e-2):
        raise InputError(f"perturbation must lie in [1e-9, 1e-2] (of the length), got "
                         f"{perturbation!r}")
    model = loaded(model)
    wall = time.perf_counter()
    basis = basis or lateral_basis(model, n_modes)
    if settings is None or isinstance(settings, dict):
        base = floquet_settings(model, nu, basis)
        st = type(base)(**{**base.__dict__, **(settings or {})})
        st.check()
    else:
        st = settings
    st = type(st)(**{**st.__dict__, "samples_per_rev": SAMPLES_PER_REV})
    h = perturbation * model.case.length
    M, X, (b0, b1), err, outside, runs = _map(model, basis, nu, gamma, st, h,
                                              differences=differences)
    # the steady motion: shooting (Newton on z(t_s + T) = z(t_s), with the measured map),
    # each step checked by a run started on its fixed point
    offset, z0, z1 = np.zeros(2 * basis.size), b0, b1
    mapped_at = (offset, (b0, b1))  # the start of the map in hand and its base run's states
    periodicity, newton, long_steps = _periodicity(z0, z1, h), 0, 0
    cap = SHOOTING_STEP * model.case.length
    mapped_here = True  # the map in hand was measured about the current start
    while periodicity > SETTLE_TOL and newton < MAX_NEWTON and long_steps < MAX_LONG_STEPS:
        try:
            dz = np.linalg.solve(np.eye(len(z0)) - M, z1 - z0)
        except np.linalg.LinAlgError:
            break
        # near a forced resonance the steady motion is large and the first Newton step,
        # from the map about the axis, overshot it (333 mm on a 460 mm shaft at the
        # laboratory's nu = 0.06): long steps are shortened and the map re-measured
        size = float(np.linalg.norm(dz))
        long_step = size > cap
        if long_step:
            dz *= cap / size
        offset = offset + np.linalg.solve(X, dz)
        if long_step:
            long_steps += 1
        else:
            newton += 1
        if long_step:
            M, X, (z0, z1), err, outside, more = _map(model, basis, nu, gamma, st, h, offset,
                                                      differences)
            mapped_at = (offset, (z0, z1))
            runs += more
        else:
            (z0, z1, _), = run_starts(model, basis, nu, gamma, st, [offset])
            runs += 1
        mapped_here = long_step
        periodicity = _periodicity(z0, z1, h)
    if periodicity > SETTLE_TOL:
        raise SolverError(f"{model.case.name}, {model.name}, nu = {nu:g}, Gamma = {gamma:g}: "
                          f"the steady motion did not settle in {newton} Newton steps and "
                          f"{long_steps} shortened ones of {1e3 * cap:.3g} mm "
                          f"(period residual {periodicity:.1e} > {SETTLE_TOL:g}, last iterate "
                          f"{1e3 * float(np.linalg.norm(z0[:basis.size])):.3g} mm off the axis: "
                          "a large forced response, as near a forced resonance, has no "
                          "small-motion steady state to linearize about); no result")
    orbit = float(np.linalg.norm(z0[:basis.size]))  # displacement part (m)
    if not mapped_here:  # linearize about the periodic orbit, not about the transient
        M, X, bases, err, outside, more = _map(model, basis, nu, gamma, st, h, offset,
                                               differences)
        mapped_at = (offset, bases)
        runs += more
    if err is None:  # forward differences: the final map's error, measured once
        err, more = _forward_error(model, basis, nu, gamma, st, h, *mapped_at, M, X)
        runs += more
    rho = _radius(M)
    step_err = None
    if step_check is None:
        step_check = model.shaft == "rigid"
    if step_check:
        coarse = 8 * max(4, round(0.75 * st.steps_per_rev / 8))
        st_c = type(st)(**{**st.__dict__, "steps_per_rev": coarse})
        Mc, *_, more = _map(model, basis, nu, gamma, st_c, h, offset, differences)
        runs += more
        ratio = (st.steps_per_rev / coarse) ** 2 - 1.0
        step_err = abs(rho - _radius(Mc)) / ratio
        err += step_err
    w, V = np.linalg.eig(M)
    order = np.argsort(-np.abs(w))
    w, V = w[order], V[:, order]
    n = basis.size
    energy = basis.modal_mass[:, None] * basis.omega[:, None] ** 2 * (
        np.abs(V[:n]) ** 2 + np.abs(V[n:]) ** 2)
    energy = energy / np.sum(energy, axis=0, keepdims=True)
    idx = np.argmax(energy, axis=0)
    share = energy[idx, np.arange(len(w))]
    per_tau = np.log(np.abs(w)) / math.pi
    c = model.case
    return MultiplierResult(
        case=c.name, model=model.name, nu=float(nu), gamma=float(gamma), multipliers=w,
        growth_per_revolution=2.0 * math.pi * per_tau,
        growth_per_second=per_tau * nu * c.omega0, mode_nu_n=basis.nu_n[idx],
        mode_index=idx, mode_share=share, error_estimate=float(err),
        liouville_error=math.nan,
        settings={**model.describe(), "method": "perturbed runs", "differences": differences, "n_modes": n,
                  "mode_kind": list(basis.kind), "perturbation_m": h,
                  "steps_per_rev": st.steps_per_rev, "step_error": step_err,
                  "integrator": integrator.estimate(basis, c, nu * c.omega0, st.steps_per_rev,
                                                    st.spectral_radius),
                  "periodicity": periodicity, "orbit_m": orbit,
                  "shooting_steps": newton + long_steps,
                  "outside": outside,
                  "runs": runs, "wall_seconds": time.perf_counter() - wall})


# ---- speeds and torques -------------------------------------------------------------------
def _check_map_options(where: str, options: dict):
    """Refuse an option :func:`period_map` does not take (every function below passes its
    options on to it)."""
    options_.check(where, options, options_.keywords(period_map, skip=("model", "nu", "gamma")))


def _point_chunk(options, items):
    return [period_map(model, nu, g, **options) for model, nu, g in items]


def period_maps(model: ExudynModel, points, **options) -> list[MultiplierResult]:
    """:func:`period_map` at every ``(nu, Gamma)`` of ``points``, one point per chunk of the
    sweep interface (parallel, cached, resumable; inside a worker a point's runs are
    sequential). The beam's points one after the other instead, each with its runs in
    parallel (:func:`run_starts`, cached per chunk): a point is 25 runs of seconds each, so
    its runs keep every core busy where a few points of unequal cost would not (the steps
    per period grow as 1 / nu: :func:`floquet_settings`).
    ``options``: those of :func:`period_map`."""
    return _period_maps([(model, nu, g) for nu, g in points], "period_maps", options)


def period_maps_of(items, **options) -> list[MultiplierResult]:
    """:func:`period_maps` of several models together: the :func:`period_map` of each
    ``(model, nu, Gamma)`` of ``items``, the rigid ones in one sweep (one point per chunk),
    then the beam's one after the other."""
    return _period_maps(items, "period_maps_of", options)


def _period_maps(items, where: str, options: dict) -> list[MultiplierResult]:
    """Every option and point checked before any work, then the maps."""
    _check_map_options(where, options)
    items = [(m, float(nu), float(g)) for m, nu, g in items]
    for _, nu, g in items:
        check_nu(nu)
        if not (math.isfinite(g) and g >= 0):
            raise InputError(f"gamma must be finite and >= 0, got {g!r}")
    out: list = [None] * len(items)
    rigid = [i for i, (m, _, _) in enumerate(items) if m.shaft != "beam"]
    names = sorted({items[i][0].name for i in rigid})
    for i, r in zip(rigid, sweep.map(_point_chunk, [items[i] for i in rigid],
                                     common=(dict(options),), chunk=1,
                                     label=f"floquet {', '.join(names)}") if rigid else []):
        out[i] = r
    for i, (m, nu, g) in enumerate(items):
        if m.shaft == "beam":
            out[i] = period_map(m, nu, g, **options)
    return out


def stability_lines(model: ExudynModel, nus, gammas, **options) -> dict:
    """Spectral radius and largest growth per revolution of the multibody model on the grid
    ``gammas x nus`` (a few lines of a stability chart: every point is a :func:`period_map`):
    ``{"nu", "gamma", "spectral_radius", "growth_per_revolution", "error_estimate",
    "points"}``, arrays of shape (len(gammas), len(nus))."""
    _check_map_options("stability_lines", options)
    nus = np.atleast_1d(np.asarray(nus, dtype=float))
    gammas = np.atleast_1d(np.asarray(gammas, dtype=float))
    res = period_maps(model, [(nu, g) for g in gammas for nu in nus], **options)
    shape = (len(gammas), len(nus))
    return {"nu": nus, "gamma": gammas,
            "spectral_radius": np.array([r.spectral_radius for r in res]).reshape(shape),
            "growth_per_revolution": np.array([r.growth_per_revolution[0] for r in res]
                                              ).reshape(shape),
            "error_estimate": float(max(r.error_estimate for r in res)), "points": res}


def zone_edge(model: ExudynModel, gamma: float, nu_unstable: float, nu_stable: float,
              xtol: float = 1e-6, **options) -> dict:
    """The zone edge between an unstable and a stable speed at ``gamma``: the root of the
    multibody model's ``spectral radius - 1`` (Brent's method, to ``xtol`` in nu), not an
    interpolation of fitted growth. ``{"nu", "bracket", "evaluations", "error_estimate"}``;
    :class:`InputError` when the two speeds do not bracket a sign change."""
    _check_map_options("zone_edge", options)
    from scipy.optimize import brentq

    evals = []

    def f(nu):
        r = period_map(model, nu, gamma, **options)
        evals.append((float(nu), r.spectral_radius, r.error_estimate))
        return r.spectral_radius - 1.0

    fu, fs = f(nu_unstable), f(nu_stable)
    if not (fu > 0 > fs):
        raise InputError(f"zone_edge: nu = {nu_unstable:g} must be unstable and {nu_stable:g} "
                         f"stable at Gamma = {gamma:g} for {model.name} (spectral radius - 1: "
                         f"{fu:.3g} and {fs:.3g})")
    a, b = sorted((nu_unstable, nu_stable))
    nu = brentq(f, a, b, xtol=xtol)
    # the estimate where the root was found: near the collision of the multiplier pair just
    # outside a zone the spectral radius is ill-conditioned (a double eigenvalue), which says
    # nothing about the edge, a simple multiplier crossing the unit circle
    last = min(evals, key=lambda e: abs(e[0] - nu))
    return {"nu": float(nu), "bracket": [float(a), float(b)], "evaluations": len(evals),
            "error_estimate": float(last[2])}


def zones(model: ExudynModel, gamma: float, nu_lo: float, nu_hi: float, n_scan: int = 41,
          xtol: float = 1e-6, **options) -> ZonesResult:
    """Unstable intervals of the multibody model in [nu_lo, nu_hi] at ``gamma``: a scan of
    ``n_scan`` points (:func:`period_maps`, parallel), every change of stability refined by
    :func:`zone_edge`. Each interval is labelled by the at-rest mode that dominates its
    largest multiplier at the centre (the multibody model does not know the paper's
    emanation points; :func:`comparisons.paper.name_zones` can name them). Intervals
    narrower than the scan step may be missed."""
    _check_map_options("zones", options)
    check_nu([nu_lo, nu_hi], "nu range")
    if not nu_lo < nu_hi:
        raise InputError(f"nu range must satisfy A < B, got {nu_lo!r}:{nu_hi!r}")
    if not (isinstance(n_scan, (int, np.integer)) and n_scan >= 3):
        raise InputError(f"n_scan must be an integer >= 3, got {n_scan!r}")
    nus = np.linspace(nu_lo, nu_hi, n_scan)
    scan = period_maps(model, [(nu, gamma) for nu in nus], **options)
    unstable = np.array([r.spectral_radius > 1.0 for r in scan])
    edges = np.flatnonzero(np.diff(unstable.astype(int)))
    bounds = []  # (lo, hi, open_lo, open_hi)
    start = None if not unstable[0] else (float(nus[0]), True)
    for i in edges:
        inside, outside = (i + 1, i) if unstable[i + 1] else (i, i + 1)
        nu = zone_edge(model, gamma, float(nus[inside]), float(nus[outside]), xtol,
                       **options)["nu"]
        if unstable[i + 1]:
            start = (nu, False)
        else:
            bounds.append((start[0], nu, start[1], False))
            start = None
    if start is not None:
        bounds.append((start[0], float(nus[-1]), start[1], True))
    intervals = []
    for lo, hi, open_lo, open_hi in bounds:
        centre = period_map(model, 0.5 * (lo + hi), gamma, **options)
        k = int(centre.mode_index[0])
        kind = centre.settings["mode_kind"][k]
        intervals.append(ZoneInterval(
            nu_lo=lo, nu_hi=hi, open_lo=open_lo, open_hi=open_hi,
            width_rpm=float(model.case.rpm(hi - lo)),
            label=f"mode nu_n = {centre.mode_nu_n[0]:.4g} ({kind})",
            growth_per_revolution=float(centre.growth_per_revolution[0])))
    return ZonesResult(case=model.case.name, model=model.name, gamma=float(gamma),
                       nu_range=(float(nu_lo), float(nu_hi)),
                       scan_step=float((nu_hi - nu_lo) / (n_scan - 1)), intervals=intervals)
