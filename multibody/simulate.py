"""Time integration of the multibody machine, with loud failures.

Integrator: Exudyn's implicit generalized-alpha (second order, index-3 constraints) at a
fixed step of ``1 / steps_per_rev`` driving revolution, spectral radius 0.8 (1.0 diverged
with these constraints; 0.8 damps the beam's torsion and axial modes, ~1e4 rad/s, while
the measured algorithmic damping of the lateral modes at 256 steps per revolution is below
2e-6, a thousandth of the bearing damping; see docs/multibody.md for the step study).
Rigid shaft: modified Newton (Jacobian kept across steps); beam: modified Newton with one
Jacobian per step, sparse LU (the same response as full Newton to 1e-7 of the peak, 1.45x
faster; see docs/multibody.md for why it was once unsafe and is not now).

Failures are loud: a Newton failure, a non-finite state, a driven spin ratio outside the
kinematically possible band ``[cos(theta), 1 / cos(theta)]`` (theta: the nominal joint
angle plus the sanity bound on the shaft's own angle; widened by the lateral angular rates
times sin(theta), which the tilted axis picks up), or a bearing-end lateral
displacement beyond ``max_deflection`` (default l / 2, i.e. 30 deg) stops the run and
raises :class:`ujoint.errors.SolverError` naming the case, the model and the simulated
time. No partial result is returned as success.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ujoint import progress
from ujoint.cases import check_nu
from ujoint.config import check_memory
from ujoint.errors import InputError, SolverError
from ujoint.results import ResponseResult

from . import geometry as geo
from .model import ExudynModel


@dataclass(frozen=True)
class StepSettings:
    """Solver settings; the defaults per shaft come from :func:`default_settings`."""

    steps_per_rev: int = 256
    samples_per_rev: int = 64
    spectral_radius: float = 0.8
    newton_rtol: float = 1e-8
    newton_atol: float = 1e-10
    modified_newton: bool = True
    jacobian_every_step: bool = False
    sparse: bool = False
    threads: int = 1
    # Exudyn's own defaults, kept switchable for the benchmark baseline only: a solution
    # file every 0.01 s and step halving on a Newton failure (which would hide failures).
    solution_file: bool = False
    adaptive_step: bool = False

    def check(self):
        if not (isinstance(self.steps_per_rev, (int, np.integer)) and self.steps_per_rev >= 8):
            raise InputError(f"steps_per_rev must be an integer >= 8, got {self.steps_per_rev!r}")
        if (not isinstance(self.samples_per_rev, (int, np.integer)) or self.samples_per_rev < 2
                or self.steps_per_rev % self.samples_per_rev):
            raise InputError(f"samples_per_rev must divide steps_per_rev ({self.steps_per_rev}),"
                             f" got {self.samples_per_rev!r}")
        if not (isinstance(self.threads, (int, np.integer)) and 1 <= self.threads <= 64):
            raise InputError(f"threads must be an integer in 1..64, got {self.threads!r}")
        if not 0.0 <= self.spectral_radius < 1.0:
            raise InputError(f"spectral_radius must lie in [0, 1), got {self.spectral_radius!r}")
        for name in ("newton_rtol", "newton_atol"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"{name} must be finite and > 0, got {v!r}")

    def halved(self, at_least: int = 64, samples_per_rev: int | None = None) -> "StepSettings":
        """These settings at half the steps per revolution (a multiple of 64, at least
        ``at_least``; ``samples_per_rev`` changed too if given): for a run that only needs
        to be near the answer (a replay, a basin), not as accurate as the one that decides."""
        steps = max(at_least, 64 * round(self.steps_per_rev / 128))
        return StepSettings(**{**self.__dict__, "steps_per_rev": steps,
                               "samples_per_rev": samples_per_rev or self.samples_per_rev})


STEPS_PER_PERIOD = 320


def resolved_modes(model: ExudynModel, nu: float) -> list[float]:
    """Natural frequencies (nu_n) the step must resolve at speed ratio ``nu``.

    Always the bearing (rigid-like) modes ``sqrt(Kx~), sqrt(Ky~)``; for the beam also its
    bending modes up to ``4 nu``, the second harmonic of the 2 nu excitation (modes above it
    respond quasi-statically, and generalized-alpha damps their unresolved part). Bending
    frequencies are bounded by the pinned-free values ``(n + 1/4)^2`` (1.5625, 5.06, ...),
    taken 2 % high so that the bound does not depend on the spring or the mesh."""
    c = model.case
    modes = [math.sqrt(c.Kx_t), math.sqrt(c.Ky_t)]
    if model.shaft == "beam":
        n = 1
        while 1.02 * (n + 0.25) ** 2 <= 4.0 * nu:
            modes.append(1.02 * (n + 0.25) ** 2)
            n += 1
    return modes


def default_steps(model: ExudynModel, nu: float) -> int:
    """Steps per driving revolution: 320 per period of the fastest resolved mode
    (:func:`resolved_modes`), at least 256, rounded up to a multiple of 64 (the output
    rate). The step study (docs/multibody.md) gives 0.2-0.4 % of the peak over 20
    revolutions of forced resonance at this density."""
    per_rev = STEPS_PER_PERIOD * max(resolved_modes(model, nu)) / nu
    return int(64 * math.ceil(max(256.0, per_rev) / 64.0))


LAB_FORCE_SCALE = 803.6  # N, J Omega0^2 / l of the built-in laboratory case


# The beam's residual cannot fall below the rounding of its axial forces, EA times the
# rounding of a node's position over an element: EA eps n (n elements). Newton failed at
# 2.5x that floor and converged from 3x on a 0.3 m, 2.4 mm aluminium rod and a 3 m, 120 mm
# steel bar (tests/test_extreme_shafts.py); the laboratory's 1e-7 N is 3.8x its floor.
ROUNDOFF_MARGIN = 3.5


def roundoff_floor(model: ExudynModel) -> float:
    """The tightest Newton residual (N) the beam can reach: ROUNDOFF_MARGIN x k eps n, k the
    section's largest force stiffness (EA; kGA where Rayleigh's shear penalty makes it
    larger: 34 EA on a steel shaft, where 1e-7 N failed the laboratory beam's first step)."""
    EA, kGA, _, _ = model.section_stiffness()
    return ROUNDOFF_MARGIN * max(EA, kGA) * float(np.finfo(float).eps) * model.elements


def default_settings(model: ExudynModel, nu: float | None = None, **changes) -> StepSettings:
    """Settings chosen by the step and mesh study (docs/multibody.md); ``nu`` sets the step
    (:func:`default_steps`; 256 per revolution without it)."""
    from ujoint import options as opts

    opts.check("default_settings", changes, opts.keywords(StepSettings))
    steps = 256 if nu is None else default_steps(model, nu)
    # The Newton tolerances below are in newtons, set on the laboratory shaft. They scale
    # with the force scale J Omega0^2 / l (= pi^4 EI / (3 l^2), the beam's own force unit)
    # both ways: a 0.6 mm aluminium rod (1/300 of the laboratory's) at 1e-8 N has 10 % of
    # its spring forces at the 1e-5 rad of a growth run in the residual (its measured flutter
    # rate came out 10x low); a 1.5 m steel tube (1200x) or the automotive shaft (2100x)
    # never reaches 1e-7 N, the rounding of its 1e6 N internal forces.
    scale = model.case.force_scale / LAB_FORCE_SCALE
    if model.shaft == "rigid":
        # 1e-8 N: at nu = 2 the inertial residuals leave 1e-10 out of reach (Newton failed)
        base = StepSettings(steps_per_rev=steps, newton_atol=1e-8 * scale)
    else:
        # One Jacobian per step: kept across steps, it fails the contraction test and costs
        # 6.6 iterations per step; rebuilt every iteration (full Newton), it costs 1.45x more
        # for the same answer. 1e-7 N is the tightest residual the beam reaches (1e-8 fails
        # under load). Looser tolerances (1e-5) are faster still but cost 25 % in accuracy at
        # the bending resonance.
        base = StepSettings(steps_per_rev=steps, newton_atol=max(1e-7 * scale, roundoff_floor(model)),
                            modified_newton=True, jacobian_every_step=True, sparse=True)
    return StepSettings(**{**base.__dict__, **changes})


# Longest run (time steps) that :func:`check_run_length` lets through. The step is fixed
# per revolution and :func:`default_steps` grows as 1 / nu, so a slow speed (nu = 1e-6)
# asks for ~1e8 steps per revolution: days of computing that no-one meant. The limits
# are generous, about 1.5-2 h of the beam at 32 elements and 10-20 min of the rigid shaft
# (:data:`SECONDS_PER_STEP`). The CLI applies them; library callers (the validation suite,
# the benchmarks) call :func:`simulate` directly and choose their own runs.
MAX_STEPS = {"beam": 5_000_000, "rigid": 20_000_000}
# Measured wall time per step (one core, lab case, default settings, Exudyn 1.13): rigid
# 3e-5 s (nu = 1e-4) to 6e-5 s (nu = 0.05); beam a + b * elements with a = 1.7e-4 s,
# b = 3.6e-5 s (2 200 steps/s at 8 elements, 750 at 32). Only for the estimate in messages.
SECONDS_PER_STEP = {"rigid": (5e-5, 0.0), "beam": (1.7e-4, 3.6e-5)}


def estimate_seconds(model: ExudynModel, steps: float) -> float:
    """Rough wall time of ``steps`` time steps of ``model`` on one core."""
    a, b = SECONDS_PER_STEP[model.shaft]
    return steps * (a + b * (getattr(model, "elements", 0) if model.shaft == "beam" else 0))


def check_run_length(model: ExudynModel, settings: StepSettings, revolutions: float,
                     hint: str = "raise nu, run fewer revolutions or fewer steps_per_rev"
                     ) -> int:
    """Number of time steps of the run; :class:`InputError` (one line: the estimate, the
    limit, ``hint``) when it exceeds :data:`MAX_STEPS`, before anything is built.

    Called by the CLI, so that ``simulate --nu 1e-6`` refuses in a second instead of
    running for days; library callers (the validation suite) choose their own runs."""
    steps = int(round(settings.steps_per_rev * revolutions))
    limit = MAX_STEPS[model.shaft]
    if steps > limit:
        raise InputError(f"{model.name}: {revolutions:g} revolutions at {settings.steps_per_rev}"
                         f" steps per revolution is {steps:.3g} time steps (about "
                         f"{_duration(estimate_seconds(model, steps))}), more than the limit "
                         f"{limit:.0e}; {hint}")
    return steps


def _duration(seconds: float) -> str:
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


@dataclass
class MultibodyResult(ResponseResult):
    """A :class:`ResponseResult` plus the raw sensor histories (SI, global frame).

    With ``record_nodes`` the outputs also hold the (nodes, samples) arrays ``nodes_*``;
    :meth:`summary` leaves them out (it reports scalar histories)."""

    raw: dict = field(default_factory=dict)

    def summary(self) -> dict:
        full = self.outputs
        try:
            self.outputs = {k: v for k, v in full.items() if np.ndim(v) == 1}
            return super().summary()
        finally:
            self.outputs = full


def _settings(exu, st: StepSettings, t_end: float, n_steps: int, sample_dt: float):
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = t_end
    ti.numberOfSteps = n_steps
    ti.adaptiveStep = st.adaptive_step  # off: a step that fails is a failure, not a retry
    ti.verboseMode = 0
    ti.generalizedAlpha.spectralRadius = st.spectral_radius
    ti.newton.relativeTolerance = st.newton_rtol
    ti.newton.absoluteTolerance = st.newton_atol
    ti.newton.useModifiedNewton = st.modified_newton
    ti.newton.modifiedNewtonJacUpdatePerStep = st.jacobian_every_step
    s.parallel.numberOfThreads = st.threads
    s.solution.file.write = st.solution_file
    if st.solution_file:
        import os
        import tempfile

        s.solution.file.name = os.path.join(tempfile.gettempdir(), "ujoint_exudyn_solution.txt")
    s.solution.sensors.writePeriod = sample_dt * (1.0 - 1e-9)
    s.show.computationTime = False
    if st.sparse:
        s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return s


def simulate(model: ExudynModel, nu: float, gamma: float, revolutions: float,
             initial=(0.0, 0.0), settings: StepSettings | None = None,
             max_deflection: float | None = None, record_nodes: bool = False,
             initial_velocity=None, initial_displacement=None) -> MultibodyResult:
    """Integrate the machine at (nu, Gamma) over ``revolutions`` driving turns.

    ``initial``: bearing-end angles (gamma0, beta0), rad. Output sampled
    ``settings.samples_per_rev`` times per driving revolution, in the paper's coordinates.

    ``record_nodes`` (beam only): also record every beam node, at the output rate, into
    ``outputs["nodes_u"]``, ``["nodes_v"]`` (global x, y position, m) and ``["nodes_du"]``,
    ``["nodes_dv"]`` (their velocities, m/s), each of shape (nodes, samples), node 0 at the
    joint; ``outputs["nodes_z"]`` (nodes, samples) is the axial position. Off by default (the
    default path adds no sensor).

    ``initial_velocity``: an increment of the initial ODE2 velocities, in the coordinate
    layout of the system (the same for every nu and Gamma of one model: e.g. an at-rest
    eigenvector scaled by its circular frequency, :meth:`multibody.modal.LateralModes.kick`);
    it is added to the steady-rotation velocities after assembly.

    ``initial_displacement``: likewise an increment of the initial ODE2 coordinates (e.g. an
    at-rest eigenvector, which lies in the constraint null space at the initial state, so the
    increment keeps the joints closed to first order). The steady-rotation velocities are not
    re-projected on the moved configuration; the solver closes that first-order gap in its
    first steps (:mod:`multibody.floquet` measures the state after them).
    """
    check_nu(nu)
    if not (np.isfinite(revolutions) and revolutions > 0):
        raise InputError(f"revolutions must be finite and > 0, got {revolutions!r}")
    if not (np.isfinite(gamma) and gamma >= 0):
        raise InputError(f"gamma must be finite and >= 0, got {gamma!r}")
    g0, b0 = (float(x) for x in initial)
    if not (abs(g0) < 0.5 and abs(b0) < 0.5):
        raise InputError(f"initial angles must be small (|angle| < 0.5 rad), got {initial!r}")
    st = settings or default_settings(model, nu)
    st.check()
    per_sample = 8 * 64 + (8 * 4 * 2 * (model.elements + 1) if record_nodes else 0)
    check_memory(st.samples_per_rev * revolutions * per_sample,  # ~ 8 sensors of 8 columns
                 f"simulate: {revolutions:g} revolutions of {model.name}", "fewer revolutions")
    c = model.case
    l = c.length
    bound = 0.5 * l if max_deflection is None else float(max_deflection)
    if not (math.isfinite(bound) and bound > 0):
        raise InputError(f"max_deflection must be finite and > 0, got {max_deflection!r}")

    exu = __import__("exudyn")
    built = model.build(nu, gamma, initial=(g0, b0), record_nodes=record_nodes)
    mbs, Omega = built.mbs, built.Omega
    ini = exu.ConfigurationType.Initial
    for name, inc, get, put in (
            ("initial_velocity", initial_velocity, mbs.systemData.GetODE2Coordinates_t,
             mbs.systemData.SetODE2Coordinates_t),
            ("initial_displacement", initial_displacement, mbs.systemData.GetODE2Coordinates,
             mbs.systemData.SetODE2Coordinates)):
        if inc is None:
            continue
        x0 = np.asarray(get(ini), dtype=float)
        dx = np.asarray(inc, dtype=float)
        if dx.shape != x0.shape or not np.all(np.isfinite(dx)):
            raise InputError(f"{name} must be a finite vector of the model's {x0.size} ODE2 "
                             f"coordinates, got shape {dx.shape}")
        if name == "initial_displacement":
            g0 = _constraint_jacobian(exu, mbs)
            put(list(_displaced(mbs, built, x0, dx)), ini)
            _close_velocity_constraints(exu, mbs, g0)
        else:
            put(list(x0 + dx), ini)
    T_rev = 2.0 * math.pi / Omega
    n_steps = int(round(st.steps_per_rev * revolutions))
    t_end = n_steps * T_rev / st.steps_per_rev
    where = f"{c.name}, {model.name}, nu = {nu:g}, Gamma = {gamma:g}"

    theta = geo.joint_angle(c.alpha0, c.delta0) + math.asin(min(1.0, bound / l))
    lo, hi = math.cos(min(theta, 1.4)), 1.0 / math.cos(min(theta, 1.4))
    s_theta = math.sin(min(theta, 1.4))
    trouble: list[str] = []  # the band applies to the joint end (for the beam: node 0)
    ovt = exu.OutputVariableType
    axis = built.sensors["_spin_axis"]

    bar = progress.Tracker(round(revolutions), f"{model.name} nu={nu:g}", "rev")

    every = st.steps_per_rev // st.samples_per_rev
    step = [0]

    def beyond(lateral, t):
        return (f"bearing-end displacement {1e3 * lateral:.4g} mm beyond the sanity bound "
                f"{1e3 * bound:.4g} mm at t = {t:.6g} s")

    def watch(mbs_, t):
        built.inputs(mbs_, t)
        step[0] += 1
        if step[0] % every:  # checked once per output sample: a failure stops within one
            return True
        bar.to(t / T_rev)
        p = built.shaft_output(ovt.Position, "end", mbs_)
        w = built.shaft_output(ovt.AngularVelocityLocal, "joint", mbs_)
        t_state = t - T_rev / st.steps_per_rev  # the state is that of the step's start
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(w))):
            trouble.append(f"non-finite state at t = {t_state:.6g} s")
            return False
        lateral = math.hypot(p[0], p[1])
        if lateral > bound:
            trouble.append(beyond(lateral, t_state))
            return False
        ratio = w[axis] / Omega
        # the joint end's own-axis rate is the Hooke ratio of its tilt plus the lateral
        # rates projected on the tilted axis (at most |w_lateral| sin(theta)): a large,
        # fast bounded response (30 deg at nu_n1) is not a failure
        # (capped: a run that spins 10 % off the band is broken, whatever its wobble)
        slack = min(0.1, math.hypot(*(w[i] for i in range(3) if i != axis)) / Omega * s_theta)
        if not lo - slack <= ratio <= hi + slack:
            trouble.append(f"driven spin ratio {ratio:.6g} outside the kinematically possible "
                           f"band [{lo - slack:.4f}, {hi + slack:.4f}] at t = {t_state:.6g} s")
            return False
        return True

    mbs.SetPreStepUserFunction(watch)
    sim = _settings(exu, st, t_end, n_steps, T_rev / st.samples_per_rev)
    wall = time.perf_counter()
    detail = ""
    printing = exu.config.printToConsole
    exu.config.printToConsole = False  # its failure banner would corrupt --json output
    try:
        ok = exu.SolveDynamic(mbs, sim, showHints=False, showCausingItems=False)
    except Exception as exc:  # Exudyn raises when Newton or the linear solver gives up
        ok = False
        detail = f" (Exudyn: {str(exc).strip().splitlines()[-1] if str(exc).strip() else exc!r})"
    finally:
        exu.config.printToConsole = printing
        bar.close()
    wall = time.perf_counter() - wall
    t_now = mbs.systemData.GetTime()
    rev = f"revolution {Omega * t_now / 2 / math.pi:.2f}"
    if trouble:
        raise SolverError(f"{where}: {trouble[0]} ({rev}); no result")
    if not ok or t_now < t_end * (1.0 - 1e-9):
        raise SolverError(f"{where}: Newton iteration failed at t = {t_now:.6g} s ({rev}){detail};"
                          f" reduce the step (--steps-per-rev, StepSettings.steps_per_rev: now "
                          f"{st.steps_per_rev}) or loosen the Newton tolerance (--newton-atol, "
                          f"StepSettings.newton_atol: now {st.newton_atol:.3g} N); no result")

    raw = {k: np.asarray(mbs.GetSensorStoredData(v)) for k, v in built.sensors.items()
           if not k.startswith("_")}
    nodes = None
    if record_nodes:
        nodes = {k: [np.asarray(mbs.GetSensorStoredData(i)) for i in built.sensors[k]]
                 for k in ("_nodes_pos", "_nodes_vel")}
    lateral = np.hypot(raw["end"][:, 1], raw["end"][:, 2])
    if np.any(lateral > bound):  # the last sample comes after the watch's last look
        i = int(np.argmax(lateral > bound))
        raise SolverError(f"{where}: {beyond(lateral[i], raw['end'][i, 0])}; no result")
    return _result(model, built, nu, gamma, raw, st, wall, n_steps, where, nodes)


def _displaced(mbs, built, q0, dq) -> np.ndarray:
    """ODE2 coordinates ``q0`` moved by ``dq`` given in the convention of Exudyn's
    linearization (its eigenvectors): additive for every coordinate except the rotation of
    a Lie-group node (the beam's), where ``dq`` is a rotation in the tangent space (the
    node's local frame, as its velocity coordinates are local angular velocities). Adding it
    to the rotation vector would be wrong away from zero: the beam's reference rotation
    vector is 120 deg (local x to the shaft axis), and the plain sum put shear strains of
    1e7 N residual into a 1e-6 m perturbation."""
    import exudyn.utilities as eu

    q = np.asarray(q0, dtype=float) + np.asarray(dq, dtype=float)
    for node in built.nodes:
        i = mbs.GetNodeODE2Index(node) + 3
        ref = np.asarray(mbs.GetNode(node)["referenceCoordinates"][3:6], dtype=float)
        R = np.asarray(eu.RotationVector2RotationMatrix(ref + q0[i:i + 3]))
        dR = np.asarray(eu.RotationVector2RotationMatrix(dq[i:i + 3]))
        # local (body-frame) increment: composing on the left failed Newton at 1e-6 m
        q[i:i + 3] = np.asarray(eu.RotationMatrix2RotationVector(R @ dR)) - ref
    return q


def _constraint_jacobian(exu, mbs) -> np.ndarray:
    """(AE, ODE2) Jacobian of the constraints at the initial state (Exudyn's static solver,
    as ``ComputeODE2Eigenvalues`` gets it; for Lie-group nodes the rotation columns are the
    local angular velocities, so ``G v`` is the constraints' velocity residual)."""
    from exudyn.solver import DeactivateWritingOfSolvers, RestoreSimulationSettings

    solver = exu.MainSolverStatic()
    sim = exu.SimulationSettings()
    store = DeactivateWritingOfSolvers(sim)
    solver.InitializeSolver(mbs, sim)
    n2 = solver.GetODE2size()
    n1 = solver.GetODE1size()
    # the ODE2 part first, as ComputeODE2Eigenvalues does: it sets up the system Jacobian
    # that the AE part is written into (without it the other blocks hold stale values)
    solver.ComputeJacobianODE2RHS(mbs, scalarFactor_ODE2=-1.0, scalarFactor_ODE2_t=0.0,
                                  scalarFactor_ODE1=0.0)
    solver.ComputeJacobianAE(mbs, scalarFactor_ODE2=1.0, scalarFactor_ODE2_t=0.0,
                             scalarFactor_ODE1=0.0, velocityLevel=False)
    jac = np.asarray(solver.GetSystemJacobian())
    solver.FinalizeSolver(mbs, sim)
    RestoreSimulationSettings(sim, store)
    return jac[0:n2, n2 + n1:].T


def _close_velocity_constraints(exu, mbs, g0: np.ndarray):
    """After a displacement of the initial state: the smallest change of the initial
    velocities that restores the velocity constraints they met before (``g0 v0`` is what the
    steady rotation gave them: the driving speed, zero elsewhere). Without it the joints'
    velocity residual ``(G - G0) v0``, of the order of the spin times the displacement, is an
    impulse that the beam's first Newton step cannot absorb."""
    ini = exu.ConfigurationType.Initial
    v0 = np.asarray(mbs.systemData.GetODE2Coordinates_t(ini), dtype=float)
    g1 = _constraint_jacobian(exu, mbs)
    r = (g1 - g0) @ v0
    dv = -np.linalg.lstsq(g1, r, rcond=None)[0]
    mbs.systemData.SetODE2Coordinates_t(list(v0 + dv), ini)


def _node_outputs(nodes, t, n, where):
    """(nodes, samples) arrays of the recorded node positions and velocities."""
    out = {}
    for key, (a, b) in (("_nodes_pos", ("nodes_u", "nodes_v")),
                        ("_nodes_vel", ("nodes_du", "nodes_dv"))):
        data = [d[:n] for d in nodes[key]]
        if any(len(d) < n or not np.allclose(d[:, 0], t) for d in data):
            raise SolverError(f"{where}: node sensor histories are not aligned in time; no result")
        arr = np.stack(data)  # (nodes, samples, 4)
        if not np.all(np.isfinite(arr)):
            raise SolverError(f"{where}: non-finite node sensor; no result")
        out[a], out[b] = arr[:, :, 1], arr[:, :, 2]
        if key == "_nodes_pos":
            out["nodes_z"] = arr[:, :, 3]
    return out


def _result(model, built, nu, gamma, raw, st, wall, n_steps, where, nodes=None):
    t = raw["end"][:, 0]
    n = min(len(v) for v in raw.values())
    raw = {k: v[:n] for k, v in raw.items()}
    t = t[:n]
    if not all(np.allclose(v[:, 0], t) for v in raw.values()):
        raise SolverError(f"{where}: sensor histories are not aligned in time; no result")
    for k, v in raw.items():
        if not np.all(np.isfinite(v)):
            raise SolverError(f"{where}: non-finite sensor '{k}'; no result")
    end, mid = raw["end"][:, 1:4], raw["mid"][:, 1:4]
    g, b = geo.angles_from_axis(end)
    outputs = {"gamma": g, "beta": b, "U@0.5": mid[:, 0], "V@0.5": mid[:, 1],
               "U@1": end[:, 0], "V@1": end[:, 1],
               "spin": raw["spin"][:, 1 + built.sensors["_spin_axis"]] / built.Omega,
               "torque": -raw["torque"][:, 1]}  # the multiplier is the reaction on the drive
    outputs["load_torque"] = np.asarray(model.load_torque(t, built.Omega, built.T0, built),
                                        dtype=float) * np.ones_like(t)
    settings = {**model.describe(), **st.__dict__, "steps": n_steps,
                "wall_seconds": wall, "wall_seconds_per_rev": wall / (built.Omega * t[-1] / 2 / np.pi)}
    if model.load_law == "driving-torque" and built.T0 > 0:
        # how closely the servo held the paper's law: the driving torque against T0 s(t)
        target = built.T0 * model._ramp(t, built.Omega)
        after = t > 1.05 * model._ramp_time(built.Omega)
        dev = np.abs(outputs["torque"] - target)[after] / built.T0
        settings["driving_torque_residual"] = float(dev.max()) if dev.size else math.nan
    x = np.vstack([outputs[k] for k in outputs])
    if nodes is not None:  # after x: x holds the scalar outputs only
        outputs.update(_node_outputs(nodes, t, n, where))
        settings["record_nodes"] = True
    return MultibodyResult(case=model.case.name, model=model.name, nu=float(nu),
                           gamma=float(gamma), tau=built.Omega * t, x=x, outputs=outputs,
                           settings=settings, raw=raw)
