"""A driveline in Exudyn whose intermediate shafts bend: geometrically exact beams between
cardan crosses, the rest of the chain as :mod:`.driveline` builds its torsion; Floquet
multipliers from one long run, strobed once a period.

Independent of the reduced models: nothing here uses their equations, only the driveline
file, the lumped chain of the shafts that do not bend
(:func:`ujoint.driveline_torsion.lumped_torsion`), and the chain's geometry at tau = 0.

The machine (global frame: the driver's). Every shaft held by two crosses (``support =
"joints"``) is ``elements`` geometrically exact beam elements on Lie-group rigid nodes
(Exudyn's ``ObjectBeamGeometricallyExact``; EA, a shear stiffness 100 times the shaft's
(Rayleigh's beam, as ``exudyn-beam``), GJ = G 2I, EI; rotary inertia ``rho 2I`` about the
axis and half of it about each lateral axis) along its fixed axis between the two cross
centres, spinning at its rigid-chain speed. Its bending and torsion are the beam's: the
lumped chain's nodes and springs on it are not built. Joint j's cross is joined to the
beam's first node by a revolute joint about ``b_j`` (it pins the end and passes the joint's
moment); at the far end the next cross sits on a revolute joint about its arm on the beam's
last node, and a revolute joint about its other arm joins it to the output yoke, which its
own revolute joint holds: the cross pins that end too. The other shafts, the driver and the
load are :class:`.driveline.ExudynTorsion`'s. The run starts untwisted and straight; the
mean torque is ramped in over ``ramp`` revolutions (``(1 - cos)/2``), and the beam's inner
nodes get a lateral velocity ``kick Omega l sin(pi z / l)`` in both planes, in one run and
its opposite in another. The steps are fixed (a period is a whole number of them, the
strobes are read by index): where Newton fails the run is repeated at twice the steps, at
most :data:`REFINE` times, both kicks at the finer steps (the result's ``steps_per_rev``).

Multipliers (:func:`multipliers`). The state at ``t_k = t_0 + k pi / Omega`` (``t_0`` the end
of the ramp plus :data:`SETTLE` revolutions) is read from sensors: the beam's inner nodes'
lateral displacement and velocity fitted by the pinned shaft's first :data:`MODES` sine
shapes in both planes, and the other bodies' angle and speed about their axes; the
deviation is half the difference of the two runs (no even orders). About the motion both
runs share, the strobed deviations obey ``y_(k+1) = M y_k`` with ``M`` the period map (to
first order in the kick). Dynamic mode decomposition of the deviations, :data:`DELAYS`
strobes stacked (a velocity read alone does not show an oscillator's phase), on the singular
directions above :data:`RANK_TOLERANCE` of the largest, gives the eigenvalues of ``M`` on the
motion the run excites: the multipliers of its modes, per period ``pi / Omega``, those of the
modes the run moves by at least :data:`EXCITED` of the largest. ``residual``: the share of
the deviations the fitted map does not reproduce (a motion not linear, or not excited
enough, shows there). Each multiplier's ``mode_share``: the share of its mode in the bending
observables (near 1 a bending mode, near 0 a torsional one; it depends on the observables'
scales, lengths per shaft length and angles in rad).
"""

from __future__ import annotations

import math

import numpy as np

from ujoint.case import shear_modulus_of
from ujoint.cases import check_nu
from ujoint.driveline_torsion import model_bending
from ujoint.errors import InputError, SolverError
from ujoint.models import EXUDYN_LATERAL, EXUDYN_TORSION
from ujoint.results import MultiplierResult

from .driveline import DEFAULT_TINY, ExudynTorsion, _settings, _solve, multiplier_result
from .model import _BEAM_AXES, _THEORY

DEFAULT_ELEMENTS = 16
DEFAULT_STEPS_PER_REV = 400
DEFAULT_RAMP = 6.0  # revolutions
SETTLE = 2.0  # revolutions after the ramp before the first strobe
DEFAULT_REVOLUTIONS = 100.0  # strobed revolutions (two strobes each)
# the kick's velocity, per Omega and shaft length: 1e-4 l of deflection, linear, and 100
# times Newton's tolerance in it (at 1e-5 l a 60-revolution run on the propeller shaft
# showed a growth of 7e-4 /rev that a 1e-4 l kick over 100 revolutions put at 3e-5)
DEFAULT_KICK = 1e-4
RANK_TOLERANCE = 1e-9
DELAYS = 3  # a velocity read alone does not show an oscillator's phase
QUIET = 1e-3
# a mode the run moves by less than this share of the largest is not reported: the base
# run is not periodic either (its start leaves a free motion, which grows in a zone), and
# its products with the kicked motion showed as multipliers of about the square of the
# growing one's modulus at 1e-4 of the motion
EXCITED = 1e-2
# where Newton fails (the end of the torque ramp on a spindle with a 0.01 kg m2 driver, at
# any elements and tolerance, 400 steps a revolution), the run is repeated at twice the
# steps, at most this many times (800 converged there in one iteration a step)
REFINE = 2
MODES = 2  # the bending shapes read, sin(k pi z / l), k = 1..MODES, in both planes


class ExudynLateral(ExudynTorsion):
    """A driveline whose intermediate shafts bend (module docstring)."""

    name = EXUDYN_LATERAL

    def __init__(self, case, segments: int = 1, elements: int = DEFAULT_ELEMENTS,
                 tiny: float = DEFAULT_TINY, steps_per_rev: int = DEFAULT_STEPS_PER_REV,
                 ramp: float = DEFAULT_RAMP):
        super().__init__(case, segments, tiny, steps_per_rev)
        if isinstance(elements, bool) or not isinstance(elements, int) or not 2 <= elements <= 200:
            raise InputError(f"model {self.name}: elements must be an integer in 2..200, "
                             f"got {elements!r}")
        if steps_per_rev % 2:
            raise InputError(f"model {self.name}: steps_per_rev must be even (two strobes a "
                             f"revolution), got {steps_per_rev!r}")
        if not (isinstance(ramp, (int, float)) and 1.0 <= ramp <= 100.0):
            raise InputError(f"model {self.name}: ramp must be 1..100 revolutions, got {ramp!r}")
        self.bending = model_bending(self.name, case, EXUDYN_TORSION)
        self.elements, self.ramp = elements, float(ramp)
        self.kick = 0.0
        self.steps_used = steps_per_rev  # the last run's (:data:`REFINE`)

    # ---- the beams -------------------------------------------------------------------------
    def _beam(self, mbs, i, F, origins, w):
        import exudyn as exu
        import exudyn.utilities as eu

        s = self.case.shafts[i - 1]
        n, l = self.elements, s.length
        R = F[i] @ _BEAM_AXES
        rotvec = list(eu.RotationMatrix2RotationVector(R))
        w_local = list(R.T @ (w * F[i][:, 2]))
        nodes = []
        for k in range(n + 1):
            z = l * k / n
            p = origins[i - 1] + F[i][:, 2] * z
            v = self.kick * w * l * math.sin(math.pi * z / l) * (F[i][:, 0] + F[i][:, 1])
            nodes.append(mbs.AddNode(eu.NodeRigidBodyRotVecLG(
                referenceCoordinates=list(p) + rotvec, initialVelocities=list(v) + w_local)))
        sec = exu.BeamSection()
        EI = s.youngs_modulus * s.area_moment
        G = shear_modulus_of(s.youngs_modulus, s.poisson_ratio)
        kGA = _THEORY["rayleigh"][0] * G * s.area
        sec.stiffnessMatrix = np.diag([s.youngs_modulus * s.area, kGA, kGA, G * 2.0 * s.area_moment,
                                       EI, EI])
        jp = s.density * 2.0 * s.area_moment
        sec.inertia = np.diag([jp, 0.5 * jp, 0.5 * jp])
        sec.massPerLength = s.density * s.area
        for k in range(n):
            mbs.AddObject(eu.ObjectBeamGeometricallyExact(
                nodeNumbers=[nodes[k], nodes[k + 1]], length=l / n, sectionData=sec))
        first = mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nodes[0]))
        last = mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nodes[-1]))
        return first, last, nodes

    def _beam_sensors(self, mbs, beams) -> list:
        import exudyn as exu
        import exudyn.utilities as eu

        ovt = exu.OutputVariableType
        out = []
        for i in sorted(beams):
            for nd in beams[i][2][1:-1]:
                out.append(tuple(mbs.AddSensor(eu.SensorNode(nodeNumber=nd, storeInternal=True,
                                                             outputVariableType=v))
                                 for v in (ovt.Displacement, ovt.Velocity)) + (i,))
        return out

    # ---- runs ------------------------------------------------------------------------------
    def _strobed_run(self, nu, gamma, revolutions, kick, spr):
        """One run kicked by ``kick`` at ``spr`` steps a revolution: (the system container,
        which keeps the system alive, the system, sensors, Omega, the shafts' frames); a
        SolverError where Newton fails."""
        import exudyn as exu

        self.kick = float(kick)
        try:
            SC, mbs, sensors, Omega, F = self.build(nu, gamma)
        finally:
            self.kick = 0.0
        steps = int(round((self.ramp + SETTLE) * spr)) + int(round(revolutions)) * spr
        t_end = steps / spr * 2.0 * math.pi / Omega
        # Newton's absolute tolerance: the torsion's (:mod:`.driveline`), or the round-off of
        # the beams' axial forces (EA 1e8 N on the propeller shaft: 3e-6 N was out of reach,
        # 1e-4 N stalled at times)
        ea = max(self.case.shafts[i - 1].youngs_modulus * self.case.shafts[i - 1].area
                 for i in self.bending)
        scale = max(float(self.chain.inertia.max()) * Omega ** 2, 1.0)
        st = _settings(exu, t_end, steps, atol=max(1e-10 * scale, 1e-11 * ea))
        st.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        # as exudyn-beam's (multibody.simulate.default_settings): one Jacobian a step; full
        # Newton diverged within two revolutions on the propeller shaft
        st.timeIntegration.newton.useModifiedNewton = True
        st.timeIntegration.newton.modifiedNewtonJacUpdatePerStep = True
        _solve(exu, mbs, st, f"{self.name} at nu = {nu:g}, {spr} steps a revolution")
        return SC, mbs, sensors, Omega, F

    def strobes(self, nu: float, gamma: float, revolutions: float = DEFAULT_REVOLUTIONS,
                kick: float = DEFAULT_KICK, steps_per_rev: int | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
        """The state at the strobes (module docstring), (K + 1, observables), scaled: lengths
        per shaft length, speeds per Omega; and which observables are the bending's. The run
        is at ``steps_per_rev`` (the model's by default), doubled where Newton fails
        (:data:`REFINE`); the steps it took are left in ``steps_used``."""
        check_nu(nu)
        first = self.steps_per_rev if steps_per_rev is None else steps_per_rev
        for k in range(REFINE + 1):
            spr = first * 2 ** k
            try:
                SC, mbs, sensors, Omega, F = self._strobed_run(nu, gamma, revolutions, kick, spr)
                break
            except SolverError as exc:
                if k == REFINE:
                    raise SolverError(f"{exc} (from {first} steps a revolution, doubled "
                                      f"{REFINE} times)") from None
        self.steps_used = spr
        half = spr // 2
        k0 = int(round((self.ramp + SETTLE) * spr))
        strobes = 2 * int(round(revolutions))
        idx = k0 + half * np.arange(strobes + 1)
        cols, beam = [], {}
        for sens in sensors:
            data = [mbs.GetSensorStoredData(x) for x in sens[:2]]
            if len(sens) == 2:  # a torsion body: its spin angle and rate (Rxyz, last)
                cols += [data[0][idx, 6:7], data[1][idx, 6:7] / Omega]
            else:  # a beam's inner node: its lateral displacement and velocity
                beam.setdefault(sens[2], []).append((data[0][idx, 1:4], data[1][idx, 1:4]))
        for i, rows in sorted(beam.items()):
            l, n = self.case.shafts[i - 1].length, self.elements
            # the sine shapes of the pinned shaft at the inner nodes, least squares
            z = np.arange(1, n) / n
            S = np.column_stack([np.sin(k * math.pi * z) for k in range(1, MODES + 1)])
            P = np.linalg.pinv(S)
            for part, unit in ((0, l), (1, Omega * l)):
                x = np.stack([r[part] for r in rows], axis=1)  # (K + 1, nodes, 3)
                for axis in F[i][:, 0], F[i][:, 1]:
                    cols.append((x @ axis) @ P.T / unit)
        Z = np.hstack(cols)
        bending = np.zeros(Z.shape[1], bool)
        bending[2 * sum(len(x) == 2 for x in sensors):] = True
        return Z, bending


def dmd_multipliers(Z: np.ndarray, bending=None, delays: int = DELAYS,
                    tol: float = RANK_TOLERANCE):
    """(multipliers, residual, each multiplier's mode's share in the ``bending`` columns) of
    the map that takes each strobed deviation ``Z`` (K + 1, m; half the difference of the
    runs kicked both ways) to the next (module docstring). The columns are dimensionless
    already and are not scaled: a column the run hardly excites
    (below :data:`QUIET` of the largest, such as the second bending shape read from a kick in
    the first) is dropped, as its round-off would otherwise weigh as much as the motion."""
    rms = np.sqrt(np.mean(Z ** 2, axis=0))
    keep = rms > QUIET * rms.max()
    D = Z[:, keep]
    bend = np.tile((np.zeros(Z.shape[1], bool) if bending is None else bending)[keep], delays)
    H = np.hstack([D[k:len(D) - delays + 1 + k] for k in range(delays)]).T  # (delays m, N)
    X, Y = H[:, :-1], H[:, 1:]
    U, s, Vt = np.linalg.svd(X, full_matrices=False)
    r = int(np.sum(s > tol * s[0]))
    U, s, Vt = U[:, :r], s[:r], Vt[:r]
    A = U.T @ Y @ Vt.T / s
    mu, W = np.linalg.eig(A)
    residual = float(np.linalg.norm(Y - U @ A @ (U.T @ X)) / np.linalg.norm(Y))
    Phi = U @ W  # the modes, unit length
    modes = np.abs(Phi) ** 2
    share = modes[bend].sum(axis=0) / np.maximum(modes.sum(axis=0), 1e-300)
    # each mode's size in the run: its largest amplitude over the strobes
    b = np.linalg.lstsq(Phi, X[:, 0], rcond=None)[0]
    size = np.abs(b) * np.maximum(1.0, np.abs(mu)) ** X.shape[1]
    keep = size >= EXCITED * size.max()
    order = np.argsort(-np.abs(mu[keep]))
    return mu[keep][order], residual, share[keep][order]


def multipliers(model: ExudynLateral, nu: float, gamma: float,
                revolutions: float = DEFAULT_REVOLUTIONS, kick: float = DEFAULT_KICK
                ) -> MultiplierResult:
    """The multipliers over one period ``pi / Omega`` of the modes one run excites (module
    docstring)."""
    Z, bending = model.strobes(nu, gamma, revolutions, kick)
    spr = model.steps_used
    Zm = model.strobes(nu, gamma, revolutions, -kick, steps_per_rev=spr)[0]
    if model.steps_used != spr:  # the second run needed finer steps: both at those
        Z = model.strobes(nu, gamma, revolutions, kick, steps_per_rev=model.steps_used)[0]
    # half the difference of the runs kicked both ways: the deviation without its even
    # orders in the kick (the products of the base run's free motion with the kicked one
    # are odd and stay: dmd_multipliers leaves out the modes they make, EXCITED)
    Z = 0.5 * (Z - Zm)
    mu, residual, share = dmd_multipliers(Z, bending)
    return multiplier_result(
        model, nu, gamma, mu, residual,
        {"elements": model.elements, "segments": model.segments,
         "steps_per_rev": model.steps_used, "ramp": model.ramp, "revolutions": revolutions,
         "kick": kick, "residual": residual}, share=share)
