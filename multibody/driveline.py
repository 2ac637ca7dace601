"""A driveline's torsion built in Exudyn: rigid bodies on revolute joints, cardan crosses
made of joints, torsional spring-dampers, with Floquet multipliers from perturbed runs.

Independent of the reduced models: nothing here uses their equations, only the driveline
file and the machine it declares (:func:`ujoint.driveline_torsion.lumped_torsion`: which
inertias sit where, which springs join them), and the chain's geometry at tau = 0 (frames
and cross arms, :class:`ujoint.driveline.Chain`).

Bodies (global frame: the driver's, its axis Z):

* the **source**: a body on a revolute joint about Z whose spin coordinate is prescribed
  ``Omega t`` (a coordinate constraint, as in :mod:`.model`); a torque-driven source is
  instead the chain's node 0, free, with the mean torque ``T0`` about Z on it;
* every **node** of the lumped chain: a rigid body (Tait-Bryan node, spin last) of the
  node's polar inertia on a revolute joint to ground about its shaft's fixed axis, at the
  node's station along it (the lateral motion is held: this is the torsion alone);
* every **joint** j: a cross (rigid body) on a revolute joint about its arm ``a_j`` to the
  incoming body (the source or node p), and joined about its arm ``b_j`` to the joint's
  output **yoke**, a body on a revolute joint to ground about the outgoing shaft's axis.
  The cross-yoke joint constrains only the two rotations across ``b_j``: the yoke's
  position is held by its own revolute joint, and a full revolute there would constrain
  it twice (a closed loop). Cross and yoke carry ``tiny`` times the smallest node inertia:
  the reduced model's massless yoke, whose fast mode the integrator's high-frequency
  damping removes;
* the **springs**: torsional spring-dampers about the shaft's axis between consecutive
  bodies of a shaft (the first from the yoke); a constant-speed load is a second
  prescribed body, the far end of the last spring; an inertia load is its node with the
  mean torque ``-T0`` and a damper to a reference body turning at ``Omega t``.

Period map: the torsion's linearized map over one period ``pi / Omega`` of the joints'
2 Omega excitation about the chain's periodic steady motion (found by Newton's method on
the same map, :func:`period_map`), from central differences of runs perturbed in each
node's angle and speed (``h`` rad, ``h Omega`` rad/s), read at ``t_s`` and ``t_s + pi /
Omega`` (:data:`T_S` revolutions in, after the start's transient in the cross and yoke).
"""

from __future__ import annotations

import math

import numpy as np

from ujoint import options as options_
from ujoint.cases import check_nu
from ujoint.errors import InputError, SolverError
from ujoint.models import EXUDYN_TORSION
from ujoint.results import MultiplierResult, ZonesResult
from ujoint.rotations import rotation
from ujoint.zone_scan import scan_zones

T_S = 0.5  # revolutions before the map's first reading
DEFAULT_TINY = 1e-5
DEFAULT_STEPS_PER_REV = 400
DEFAULT_PERTURBATION = 1e-6  # rad
ORBIT_ITERATIONS = 8  # maps in the Newton search of the periodic steady motion (one step
# reached it on the propeller shafts and a spindle: the map is nearly linear)
SPECTRAL_RADIUS = 0.9  # generalized-alpha: damps the cross and yoke's fast modes
# the spectral radius above 1 that counts as unstable: the map's round-off (measured 1e-9
# outside the zones of an undamped chain)
UNSTABLE_TOLERANCE = 1e-7
HINTS = False


def _frame(z):
    """A right-handed frame with third column ``z``."""
    z = np.asarray(z, float) / np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z) if abs(z[1]) < 0.9 else np.cross([1.0, 0.0, 0.0], z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


class _Builder:
    """The bodies and joints both Exudyn chains are made of (module docstring)."""

    def __init__(self, mbs, prescribed_inertia: float):
        import exudyn as exu
        import exudyn.utilities as eu

        self.mbs, self.exu, self.eu = mbs, exu, eu
        self.ground = mbs.CreateGround(referencePosition=[0.0, 0.0, 0.0])
        self.prescribed_inertia = prescribed_inertia

    def body(self, R, pos, J, w, angle=0.0, omega_off=0.0):
        """A rigid body with frame R at pos, isotropic inertia J, turning at w about R's
        z (a scalar) or at the vector w; its Rxyz spin coordinate offset by ``angle``."""
        mbs, k = self.mbs, R[:, 2]
        b = mbs.CreateRigidBody(
            referencePosition=list(pos), referenceRotationMatrix=R,
            initialAngularVelocity=list((w + omega_off) * k) if np.ndim(w) == 0 else list(w),
            inertia=self.eu.RigidBodyInertia(mass=1.0, inertiaTensor=np.diag([J, J, J])),
            nodeType=self.exu.NodeType.RotationRxyz)
        if angle:  # the Rxyz spin coordinate turns the body about its own z, the axis
            # (not initialRotationMatrix: given equal to the reference it left a rotation
            # constraint degenerate, one redundant constraint and one spurious freedom)
            nd = mbs.GetObject(b)["nodeNumber"]
            mbs.SetNodeParameter(nd, "initialCoordinates", [0.0] * 5 + [float(angle)])
        return b

    def on_axis(self, b, pos, k):
        self.mbs.CreateRevoluteJoint(itemNumbers=[self.ground, b], position=list(pos),
                                     axis=list(k))

    def prescribed(self, R, pos, rate, lag):
        """A body on a revolute joint about R's z whose spin coordinate is set to
        ``Omega t + lag`` by the pre-step function: (body, constraint, lag)."""
        eu, mbs = self.eu, self.mbs
        b = self.body(R, pos, self.prescribed_inertia, rate)
        self.on_axis(b, pos, R[:, 2])
        nd = mbs.GetObject(b)["nodeNumber"]
        ng = mbs.AddNode(eu.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
        mg = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=ng, coordinate=0))
        ms = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=nd, coordinate=5))
        cc = mbs.AddObject(eu.CoordinateConstraint(markerNumbers=[mg, ms], offset=lag))
        return b, cc, lag

    def joint(self, incoming, j, kin, F, origins, speed, cross_inertia, yoke_inertia,
              turned: float = 0.0, output=None, pinned: bool = False):
        """Joint j's cross on a revolute joint about its arm a_j to ``incoming``, joined
        across its arm b_j to the output yoke (a body on its own revolute joint, so the two
        rotations only); returns the yoke. ``turned``: the incoming body starts turned by
        this angle (rad) about its axis from the rigid chain's position (its static twist):
        the cross and the yoke then start where that input puts them (the cross turned with
        the input and about a_j so that b_j stays square to the output axis, the yoke by the
        exact joint's output angle), so that no constraint is violated at t = 0.
        ``output``: a beam's end node marker to join the cross to about b_j (a revolute:
        the cross pins the beam's end) instead of a yoke, returned as given; ``incoming`` a
        marker (a beam's far end) and ``pinned``: the yoke's revolute holds the cross's
        position too (the beam's end is free otherwise)."""
        mbs = self.mbs
        a, bb = (x[:, 0] for x in kin.arms[j - 1])
        pj = origins[j - 1]
        k_in, k_out = F[j - 1][:, 2], F[j][:, 2]
        w_in, w_out = speed[j - 1] * k_in, speed[j] * k_out
        # the cross turns with the input about a and with the output about b
        coef = np.linalg.lstsq(np.column_stack([a, -bb]), w_out - w_in, rcond=None)[0]
        Rc = np.column_stack([a, bb, np.cross(a, bb)])
        cross = self.body(Rc, pj, cross_inertia, w_in + coef[0] * a)
        yoke_angle = 0.0
        if turned:
            R1 = rotation(k_in, turned)
            a1 = R1 @ a
            b1 = np.cross(k_out, a1)
            b1 /= np.linalg.norm(b1)
            if b1 @ (R1 @ bb) < 0.0:
                b1 = -b1
            chi = math.atan2(np.cross(R1 @ bb, b1) @ a1, (R1 @ bb) @ b1)
            # the node's Rxyz coordinates add to its reference ones
            to = self.eu.RotationMatrix2RotXYZ
            delta = np.asarray(to(rotation(a1, chi) @ R1 @ Rc)) - np.asarray(to(Rc))
            delta = (delta + math.pi) % (2.0 * math.pi) - math.pi
            nd = mbs.GetObject(cross)["nodeNumber"]
            mbs.SetNodeParameter(nd, "initialCoordinates", [0.0] * 3 + [float(x) for x in delta])
            yoke_angle = math.atan2(np.cross(bb, b1) @ k_out, bb @ b1)
        mbs.CreateGenericJoint(itemNumbers=[incoming, cross], position=[] if pinned else list(pj),
                               rotationMatrixAxes=_frame(a), constrainedAxes=[1, 1, 1, 1, 1, 0])
        if output is not None:
            mbs.CreateGenericJoint(itemNumbers=[cross, output], position=[],
                                   rotationMatrixAxes=_frame(bb), constrainedAxes=[1, 1, 1, 1, 1, 0])
            return output
        yoke = self.body(F[j], pj, yoke_inertia, speed[j], yoke_angle)
        self.on_axis(yoke, pj, F[j][:, 2])
        mbs.CreateGenericJoint(itemNumbers=[cross, yoke], position=list(pj),
                               rotationMatrixAxes=_frame(bb),
                               constrainedAxes=[int(pinned)] * 3 + [1, 1, 0])
        return yoke


def _geometry(driveline):
    """(every shaft's fixed frame, the chain's kinematics at tau = 0 (speeds, cross arms),
    each joint's centre: joint j at origins[j - 1], the last shaft's far end last)."""
    ch = driveline.chain()
    F = ch.frames()
    origins = [np.zeros(3)]
    for j, s in enumerate(driveline.shafts, start=1):
        origins.append(origins[-1] + F[j][:, 2] * s.length)
    return F, ch.kinematics(np.array([0.0])), origins


def _settings(exu, t_end, steps, rtol=1e-10, atol=1e-12):
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime, ti.numberOfSteps, ti.verboseMode = t_end, steps, 0
    ti.generalizedAlpha.spectralRadius = SPECTRAL_RADIUS
    ti.newton.relativeTolerance, ti.newton.absoluteTolerance = rtol, atol
    # the readings are taken by step index (a period is a whole number of steps): Exudyn's
    # default halves a step whose Newton fails, which moved the strobes of a spindle's run
    # off their times by up to 0.9 of a step (31334 steps for 27200, and a fitted map that
    # missed 30 % of the motion); a step that fails is a failure here
    ti.adaptiveStep = False
    s.solution.file.write = False
    s.solution.sensors.writePeriod = t_end / steps * (1 - 1e-9)
    return s


def _solve(exu, mbs, s, where):
    try:
        ok = exu.SolveDynamic(mbs, s, showHints=HINTS, showCausingItems=HINTS)
    except Exception as exc:  # Exudyn raises its own SolverError
        raise SolverError(f"{where}: the Exudyn run failed ({exc})") from None
    if not ok:
        raise SolverError(f"{where}: the Exudyn run failed")


def kinematic_speeds(driveline, revolutions: float = 1.0, steps_per_rev: int = 720):
    """(tau, speed ratios (n + 1, T)) of every shaft of the rigid chain in Exudyn: the
    source prescribed, each shaft one body on a revolute joint about its axis, the crosses
    as in :class:`ExudynTorsion`, no springs: kinematically driven, so the speeds are the
    Hooke joints' up to the integrator's step error (against
    :meth:`ujoint.driveline.Chain.kinematics` in the tests)."""
    import exudyn as exu

    F, kin, origins = _geometry(driveline)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    B = _Builder(mbs, 1.0)
    Omega = 1.0
    speed = kin.speed[:, 0]
    source, cc, _ = B.prescribed(F[0], origins[0] - 0.1 * F[0][:, 2], Omega, 0.0)
    shafts, prev = [source], source
    for j in range(1, len(driveline.joints) + 1):
        prev = B.joint(prev, j, kin, F, origins, speed, 1e-2, 1.0)
        shafts.append(prev)
    mbs.SetPreStepUserFunction(lambda m, t: m.SetObjectParameter(cc, "offset", Omega * t)
                               or True)
    ovt = exu.OutputVariableType
    sensors = [mbs.AddSensor(B.eu.SensorNode(nodeNumber=mbs.GetObject(b)["nodeNumber"],
                                             storeInternal=True,
                                             outputVariableType=ovt.Coordinates_t))
               for b in shafts]
    mbs.Assemble()
    t_end = revolutions * 2.0 * math.pi / Omega
    steps = int(round(revolutions * steps_per_rev))
    _solve(exu, mbs, _settings(exu, t_end, steps), "kinematic_speeds")
    data = [mbs.GetSensorStoredData(s) for s in sensors]
    return data[0][:, 0] * Omega, np.array([d[:, 6] for d in data]) / Omega


class ExudynTorsion:
    """The torsion of a driveline in Exudyn (module docstring)."""

    name = EXUDYN_TORSION
    # the shafts that bend (their nodes and inner springs become a beam: the subclass
    # multibody.driveline_lateral.ExudynLateral) and the revolutions over which the mean
    # torque is ramped in from an untwisted start (0: applied at t = 0 on the static twist)
    bending: tuple = ()
    ramp: float = 0.0

    def __init__(self, case, segments: int = 1, tiny: float = DEFAULT_TINY,
                 steps_per_rev: int = DEFAULT_STEPS_PER_REV):
        from ujoint.driveline_torsion import model_chain

        chain = model_chain(self.name, case, segments)
        if not (isinstance(tiny, float) and 0.0 < tiny <= 0.01):
            raise InputError(f"tiny must be a float in (0, 0.01], got {tiny!r}")
        if isinstance(steps_per_rev, bool) or not isinstance(steps_per_rev, int) \
                or steps_per_rev < 32:
            raise InputError(f"steps_per_rev must be an integer >= 32, got {steps_per_rev!r}")
        self.case, self.chain = case, chain
        self.segments = int(segments)
        self.tiny = tiny
        self.steps_per_rev = steps_per_rev
        self.n_dof = len(self.chain.nodes)
        self.dof_names = tuple(n[0] for n in self.chain.nodes)

    # ---- the machine --------------------------------------------------------------------
    def build(self, nu: float, gamma: float, start=None):
        """The system at speed ratio ``nu`` and torque group ``gamma``; ``start``: the
        nodes' angle and speed offsets (rad, rad/s) at t = 0, or None."""
        import exudyn as exu
        import exudyn.utilities as eu

        d, ch = self.case, self.chain
        Omega = float(nu) * d.omega0
        T0 = d.torque(gamma)
        F, kin, origins = _geometry(d)
        speed = kin.speed[:, 0] * Omega
        n = self.n_dof
        off = np.zeros(2 * n) if start is None else np.array(start, float)
        # every node starts at its static twist under the mean torque (so that the torque,
        # applied from t = 0, starts no free oscillation), plus the perturbation
        twist, load_lag = ch.static_twist(T0)
        if not self.ramp:
            off[:n] += twist
        small = self.tiny * float(ch.inertia.min())

        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        B = _Builder(mbs, float(ch.inertia.max()))
        body, on_axis, prescribed = B.body, B.on_axis, B.prescribed

        constraints = []
        source = None
        if ch.source_node is None:
            source, cc, _ = prescribed(F[0], origins[0] - 0.1 * F[0][:, 2], Omega, 0.0)
            constraints.append((cc, 0.0))
        bodies = []  # the node bodies (None: a node of a bending shaft, in its beam)
        for i, (name, J, s, z) in enumerate(ch.nodes):
            if s in self.bending:
                bodies.append(None)
                continue
            R = F[s]
            pos = (origins[s - 1] + R[:, 2] * z if s > 0 else
                   origins[0] - (0.1 if i == ch.source_node else 0.05) * R[:, 2])
            b = body(R, pos, J, speed[s], off[i], off[n + i])
            on_axis(b, pos, R[:, 2])
            bodies.append(b)

        def item(idx):
            return source if idx is None else bodies[idx]

        ramped = []  # (object or load, parameter, its full value): set to value x ramp(t)
        if ch.source_node is not None:  # the torque-driven source: the mean torque on it
            ld = mbs.CreateTorque(itemNumber=bodies[ch.source_node],
                                  loadVector=list(T0 * F[0][:, 2]))
            ramped.append((ld, "loadVector", T0 * F[0][:, 2]))
        beams = {i: self._beam(mbs, i, F, origins, speed[i]) for i in self.bending}
        for i_spring, (p, q, k, j, _) in enumerate(ch.springs):
            # the shaft the spring lies on: joint j's outgoing one, else its nodes' shaft
            s = j if j is not None else ch.nodes[q if q is not None else p][2]
            if s in beams and j is None:
                continue  # within a bending shaft: its beam's torsion
            if j is not None and j in beams:  # the cross joined to the beam's first node
                B.joint(item(p), j, kin, F, origins, speed, small, small, output=beams[j][0])
                continue
            if j is not None and j - 1 in beams:  # the cross on the beam's far end
                left = B.joint(beams[j - 1][1], j, kin, F, origins, speed, small, small,
                               pinned=True)
            elif j is not None:
                left = B.joint(item(p), j, kin, F, origins, speed, small, small,
                               turned=0.0 if p is None else float(off[p]))
            else:
                left = item(p)
            if q is None:  # the constant-speed load: a prescribed body at the end
                R = F[len(d.shafts)]
                pos = origins[-1] + 0.05 * R[:, 2]
                lag = 0.0 if self.ramp else load_lag
                right, cc, _ = prescribed(R, pos, Omega, lag)
                constraints.append((cc, lag))
                if self.ramp:
                    ramped.append((cc, "lag", load_lag))
            else:
                right = bodies[q]
            axis = F[s][:, 2]
            mbs.CreateTorsionalSpringDamper(itemNumbers=[left, right], position=list(origins[s]),
                                            axis=list(axis), stiffness=k, damping=(
                                                ch.coupling_damping if i_spring == 0 else 0.0),
                                            offset=0.0)
        if ch.load_node is not None:
            ln = ch.load_node
            R = F[len(d.shafts)]
            pos = origins[-1] + 0.05 * R[:, 2]
            load_ref, cc, _ = prescribed(R, pos, Omega, 0.0)
            constraints.append((cc, 0.0))
            sd = mbs.CreateTorsionalSpringDamper(
                itemNumbers=[bodies[ln], load_ref], position=list(pos), axis=list(R[:, 2]),
                stiffness=0.0, damping=d.load.damping, torque=-T0)
            ramped.append((sd, "torque", -T0))
        t_ramp = self.ramp * 2.0 * math.pi / Omega
        ramping = [bool(self.ramp)]  # until the first step after the ramp sets the full values

        def pre(mbs_, t):
            r = 1.0 if t >= t_ramp else 0.5 * (1.0 - math.cos(math.pi * t / t_ramp))
            lags = {c: v * r for c, name, v in ramped if name == "lag"}
            for c, lag in constraints:
                mbs_.SetObjectParameter(c, "offset", Omega * t + lags.get(c, lag))
            if ramping[0]:
                ramping[0] = t < t_ramp
                for c, name, v in ramped:
                    if name == "loadVector":
                        mbs_.SetLoadParameter(c, name, list(v * r))
                    elif name == "torque":
                        mbs_.SetObjectParameter(c, name, v * r)
            return True

        mbs.SetPreStepUserFunction(pre)
        sensors = []
        ovt = exu.OutputVariableType
        for b in bodies:  # Rxyz coordinates: the last is the spin about the node's axis
            if b is None:
                continue
            nd = mbs.GetObject(b)["nodeNumber"]
            sensors.append(tuple(mbs.AddSensor(eu.SensorNode(
                nodeNumber=nd, storeInternal=True, outputVariableType=v))
                for v in (ovt.Coordinates, ovt.Coordinates_t)))
        sensors += self._beam_sensors(mbs, beams)
        mbs.Assemble()
        return SC, mbs, sensors, Omega, F

    def _beam(self, mbs, i, F, origins, w):  # pragma: no cover - the subclass's
        raise NotImplementedError

    def _beam_sensors(self, mbs, beams) -> list:
        return []

    def run(self, nu, gamma, revolutions, start=None):
        """(t, angles (n, T) about each node's axis from its reference, speeds (n, T))."""
        import exudyn as exu

        SC, mbs, sensors, Omega, F = self.build(nu, gamma, start)
        t_end = revolutions * 2.0 * math.pi / Omega
        steps = int(round(revolutions * self.steps_per_rev))
        # Newton's absolute tolerance on the chain's inertial torque scale J Omega^2: with no
        # load torque the relative test has no scale, and 1e-12 N m is below the round-off
        # of the residual (1e-13 J Omega^2)
        atol = 1e-12 * max(1.0, float(self.chain.inertia.max()) * Omega ** 2)
        _solve(exu, mbs, _settings(exu, t_end, steps, atol=atol), f"{self.name} at nu = {nu:g}")
        t, ang, spd = None, [], []
        for sq, sv in sensors:
            q, v = mbs.GetSensorStoredData(sq), mbs.GetSensorStoredData(sv)
            t = q[:, 0]
            ang.append(q[:, 6])
            spd.append(v[:, 6])
        return t, np.array(ang), np.array(spd)

    def _states(self, nu, gamma, start):
        """The state (angles, speeds / Omega) at t_s and one period later."""
        Omega = nu * self.case.omega0
        rev = T_S + 0.5
        _, a, w = self.run(nu, gamma, rev, start)
        i0, i1 = (int(round(r * self.steps_per_rev)) for r in (T_S, rev))
        return (np.concatenate([a[:, i0], w[:, i0] / Omega]),
                np.concatenate([a[:, i1], w[:, i1] / Omega]))


def _map(model, nu, gamma, start, h, central):
    """The states at t_s and one period later of the run from ``start`` (offsets at t = 0,
    rad and rad/s), and their derivatives (X, Y) by the start's offset (its speeds per
    Omega), from runs perturbed by ``h`` in each: central differences, or one-sided ones
    (half the runs; the orbit's Newton steps need no more). Also the one-sided Y when
    central (the error estimate)."""
    n = model.n_dof
    Omega = nu * model.case.omega0
    base = model._states(nu, gamma, start)
    X, Y, Yp = (np.zeros((2 * n, 2 * n)) for _ in range(3))
    for c in range(2 * n):
        e = np.zeros(2 * n)
        e[c] = h if c < n else h * Omega
        xp, yp = model._states(nu, gamma, start + e)
        if central:
            xm, ym = model._states(nu, gamma, start - e)
            X[:, c], Y[:, c] = (xp - xm) / (2 * h), (yp - ym) / (2 * h)
            Yp[:, c] = (yp - base[1]) / h - (xp - base[0]) / h
        else:
            X[:, c], Y[:, c] = (xp - base[0]) / h, (yp - base[1]) / h
    return base, X, Y, Yp


def period_map(model: ExudynTorsion, nu: float, gamma: float,
               h: float = DEFAULT_PERTURBATION, start=None) -> MultiplierResult:
    """The torsion's multipliers over one period pi / Omega about the chain's periodic
    steady motion (module docstring). The orbit: Newton's method on the start's offsets
    (``start``: the first guess, default none: the static twist on the rigid kinematics)
    until the state one period after t_s is the state at t_s (every shaft half a turn on)
    to ``h`` (rad, and per Omega in speed), its first step from one-sided differences and
    any later one from the central map of the check before it; then the
    map about it from central differences of ``4 n`` runs perturbed by ``h`` rad in each
    node's angle and ``h Omega`` in its speed. The map along the run from the static twist
    is not the orbit's: its free oscillation (3e-3 rad/s per Omega on a propeller shaft)
    moved a two-joint spindle's principal zone by 1.6 ppm. ``error_estimate``: the
    spectral radius of the central-difference map against the one-sided one (an upper
    bound of the perturbation error)."""
    check_nu(nu)
    if not (isinstance(h, float) and 0.0 < h < 1e-2):
        raise InputError(f"h must be a float in (0, 0.01) rad, got {h!r}")
    n = model.n_dof
    Omega = nu * model.case.omega0
    e = np.zeros(2 * n) if start is None else np.array(start, dtype=float)
    if e.shape != (2 * n,) or not np.all(np.isfinite(e)):
        raise InputError(f"start must be {2 * n} finite offsets (the nodes' angles, rad, then "
                         f"speeds, rad/s), got {start!r}")
    half_turn = np.concatenate([np.full(n, math.pi), np.zeros(n)])
    central, residual, steps = False, math.inf, 0
    for _ in range(ORBIT_ITERATIONS + 1):
        base, X, Y, Yp = _map(model, nu, gamma, e, h, central)
        r = base[1] - half_turn - base[0]
        r[:n] = np.remainder(r[:n] + math.pi, 2.0 * math.pi) - math.pi  # whatever the wrap
        residual = float(np.max(np.abs(r)))
        if central and residual <= h:
            break
        if residual > h:
            step = np.linalg.solve(Y - X, -r)
            step[n:] *= Omega  # the speeds' offsets in rad/s
            e, steps = e + step, steps + 1
        central = True  # every map after the first: the multipliers' (if periodic)
    else:
        raise SolverError(f"{model.name} at nu = {nu:g}: no periodic steady motion after "
                          f"{steps} Newton steps (its period residual {residual:.2g} "
                          f"against {h:g})")
    M = Y @ np.linalg.inv(X)
    w = np.linalg.eigvals(M)
    w = w[np.argsort(-np.abs(w))]
    one_sided = np.linalg.eigvals((Yp + X) @ np.linalg.inv(X))
    err = abs(float(np.max(np.abs(one_sided))) - float(abs(w[0])))
    return multiplier_result(
        model, nu, gamma, w, err,
        {"n_dof": n, "segments": model.segments, "steps_per_rev": model.steps_per_rev,
         "tiny": model.tiny, "perturbation": h, "orbit_start": e.tolist(),
         "orbit_residual": residual, "newton_steps": steps},
        liouville=float(abs(abs(np.prod(w)) - 1.0)) if not _damped(model) else 0.0)


def multiplier_result(model, nu, gamma, w, error, settings, liouville=0.0, share=None):
    """The :class:`MultiplierResult` of a driveline's multipliers ``w`` over one period
    pi / Omega (largest first); ``share``: each one's mode's share of a kind (None: not
    known)."""
    per_period = np.log(np.abs(w))
    none = np.full(len(w), -1)
    return MultiplierResult(
        case=model.case.name, model=model.name, nu=float(nu), gamma=float(gamma),
        multipliers=w, growth_per_revolution=2.0 * per_period,
        growth_per_second=per_period * nu * model.case.omega0 / math.pi,
        mode_nu_n=np.full(len(w), np.nan), mode_index=none,
        mode_share=np.full(len(w), np.nan) if share is None else share, error_estimate=error,
        liouville_error=liouville,
        settings={**settings, "idealization": model.case.idealization.as_dict()},
        mode_pair=none)


def _damped(model) -> bool:
    d = model.case
    return bool(d.driver.damping or d.load.damping)


def zones(model: ExudynTorsion, gamma: float, nu_lo: float, nu_hi: float, n_scan: int = 21,
          xtol: float = 1e-7, **options) -> ZonesResult:
    """Unstable intervals in [nu_lo, nu_hi] at ``gamma``: a scan of ``n_scan`` period maps,
    every change of stability refined by Brent's method on ``spectral radius - 1`` to
    ``xtol`` in nu. Intervals narrower than the scan step may be missed."""
    options_.check("zones", options, {"h"})  # not start: the scan's maps find their own
    return scan_zones(model, gamma, nu_lo, nu_hi, n_scan, xtol,
                      lambda nu: period_map(model, nu, gamma, **options),
                      lambda c: f"torsion, multiplier {c.multipliers[0].real:+.4g}",
                      UNSTABLE_TOLERANCE)
