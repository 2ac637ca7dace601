"""The paper's machine built in Exudyn: driving shaft, cardan cross, driven shaft, bearing.

Independent of the reduced models: nothing here uses their equations of motion, only the
case parameters of :class:`ujoint.cases.Case` and the joint geometry of :mod:`.geometry`.

Bodies and joints (global frame = undeflected driven frame xyz, see :mod:`.geometry`):

* driving shaft: a rigid body (Tait-Bryan node) on a revolute joint to ground about K;
  a coordinate constraint on its spin angle prescribes ``Omega t`` (constant speed).
  The constraint's Lagrange multiplier is the driving torque.
* cardan joint: a cross-piece rigid body (Tait-Bryan node, spin last) on two revolute joints,
  about a1 to the driving body and about a2 to the driven shaft, both at O.
  Its inertia is ``cross_inertia`` (default 1 % of the shaft's polar inertia, isotropic).
* driven shaft: ``"rigid"``, one rigid body (Tait-Bryan node, spin last; mass m, transverse
  inertia m l^2/12 about the centre of mass, polar inertia eta J: J = m l^2 / 3 about O as in
  the case); or ``"beam"``,
  ``elements`` 3D geometrically exact (shear-deformable) beam elements on Lie-group rigid
  nodes with EA, kGA, GJ = G 2I, EI and section inertias (polar Jz/l, bending half of it);
  ``beam_theory`` can remove shear (Rayleigh) and rotary inertia (Euler-Bernoulli).
* bearing at z = l: ``"fixed"``, a Cartesian spring-damper (kx, ky, cx, cy) along the fixed
  lateral axes x, y of the undeflected frame, free axially and in every rotation; or
  ``"paper"``, the law of eqs 9-10: forces ``-Kx l sin b i2 + Ky l sin g cos b j2`` and
  ``-Cx l b' cos g i2 + Cy l g' j2`` along the moving axes i2, j2 of the bearing-end chord.
  Both are the same to first order; ``"fixed"`` is the default (a physical bearing).
  ``"pinned"``: the beam's end point at z = l is held at (0, 0, l) by a spherical joint to
  ground (lateral and axial translation fixed, every rotation free); the load torque stays as
  ``load_type`` says. ``"cross"``: a second cardan cross at z = l built from joints (see
  below); it pins the end too. With either, the shaft is pinned at both ends: there is no
  bearing spring, no bearing damper and no bearing (rigid-like) mode pair, and the
  like-with-like reduced model is the finite-element shaft with ``end="pinned"``
  (:meth:`ExudynModel.reduced_equivalent`). Both need ``exudyn-beam``: a rigid shaft held at
  O and at z = l has no lateral freedom left, and its axial position at z = l would be
  constrained twice.
* second cardan cross (``bearing="cross"``): a cross-piece rigid body at (0, 0, l)
  (Tait-Bryan node, spin last; mass 1 % of the shaft's, isotropic inertia
  ``cross_inertia``, as the first cross) on two revolute joints: about ``b2`` to the driven
  shaft's end node (b2 = the first cross's shaft-side arm a2, perpendicular to the shaft and
  fixed in its end frame, so the two yokes of the driven shaft are **in phase**), and about
  ``b1 = unit(b2 x e_z)`` to a **load shaft**: a rigid body at (0, 0, l) (mass 1 % of the
  shaft's, isotropic inertia ``load_inertia``, default the shaft's polar inertia Jz) on a
  revolute joint to ground about the global z axis, so its axis is fixed. The load torque
  ``-T_L`` acts on the load shaft about that fixed axis. The driven shaft's end then
  receives the Hooke joint's moment: on average the semitangential (conservative) torque
  ``-T (z + t_perp / 2)`` of docs/torque.md, plus parts at 2 Omega (for a straight shaft
  the yoke phase only changes those). The cross pins the shaft's end to the load shaft's
  axis: the support changes from the bearing springs to a pinned end.
* load: a torque at the bearing end, ``-T_L`` with
  ``T_L = T0 s(t) q(t)``: ``s`` a smooth ramp ``(1 - cos(pi t / t_r)) / 2`` over
  ``ramp_revolutions`` driving turns and ``T0 = 2 J Omega0^2 Gamma``.
  ``load="power"`` (default) takes ``q = 1 / p2(Omega t)`` with the nominal speed ratio of
  the undeflected joint, so that the quasi-static driving torque is the constant T0 of the
  paper (power ``T0 Omega = T_L omega``). ``load="constant"`` takes ``q = 1``; the driving
  torque then fluctuates as ``T0 p2``. A load law on the *measured* spin
  (``T0 Omega / omega``) would act as a negative torsional damper of T0 / omega, which for
  the laboratory beam is ten times the critical damping of its torsion mode, so it is not
  offered. ``load_type`` sets its direction: ``"follower"`` (default), about the shaft's own
  axis at the bearing end (a body-fixed torque, which turns with the end's slope), or
  ``"axial"``, about the fixed global z axis, the undeflected shaft axis (not body-fixed).
  The case's third type, ``"semitangential"``, is the conservative torque that a second
  Hooke joint passes on; it depends on the slopes of both shaft ends through the joint's
  moment and cannot be written honestly as a force law on one end, so it is not offered as
  a force law: ``bearing="cross"`` builds it from joints instead (the load torque then acts
  on the load shaft about its fixed axis, so ``load_type`` must be unset, ``"axial"`` or
  ``"semitangential"``; ``"follower"`` is refused).
* material damping (``shaft.material_damping_ratio`` = zeta_m > 0, beam only): Kelvin-Voigt
  bending moment ``EI (kappa + mu dkappa/dt)``, ``mu = case.kelvin_voigt_time = 2 zeta_m /
  Omega0``, with the curvature rate taken in the material (co-rotating) frame. Exudyn 1.13's
  ``ObjectBeamGeometricallyExact`` ignores ``BeamSection.dampingMatrix`` (it reads back as
  zeros: the element stores only the stiffness diagonal and the inertia), so the damping is
  one ``ObjectConnectorRigidBodySpringDamper`` per element between its two nodes, zero
  stiffness, damping ``EI mu / h`` on the two bending components of the nodes' relative
  angular velocity in the first node's (material) frame: the rate of the element's
  curvature ``(relative rotation) / h`` seen by the spinning section, the exact twin of the
  element's ``EI / h`` on the relative rotation. The spin is common to both nodes and drops
  out, so the damping is *rotating* damping (it destabilizes above a bending critical speed).
  Torsion, axial and shear are undamped. No effect on a rigid shaft.

Initial state: the steady rotation of the undeflected machine (every body with the rates
of :func:`.geometry.joint_rates`), optionally with the shaft turned rigidly about O by the
bearing-end angles (gamma0, beta0): the user's small lateral perturbation. A pinned end
(``"pinned"``, ``"cross"``) admits no rigid turn: perturb it with an initial velocity
(``simulate(..., initial_velocity=...)``, e.g. :meth:`multibody.modal.LateralModes.kick`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ujoint.cases import IDEALIZATION_FIELDS, Case
from ujoint.errors import InputError
from ujoint.idealization import Implements, refuse
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID

from . import geometry as geo
from .loads import BearingAndLoad

SHAFTS = ("rigid", "beam")
ENDS = ("bearing", "pinned", "cross")
PINNED_ENDS = ("pinned", "cross")  # the end at z = l is held on the axis: no bearing pair
# What each shaft implements of the idealization (ujoint.idealization). The rigid shaft's
# torsion is rigid by construction; "elastic" is taken in its quasi-static limit (its bearing
# modes lie far below torsion). The beam's "rigid" torsion is GJ x RIGID_TORSION_FACTOR.
IMPLEMENTS = {
    "rigid": Implements({"driver": ("constant-speed",)}),
    "beam": Implements(
        {"driver": ("constant-speed",), "load_law": ("nominal-power", "constant")},
        why={"load_law": "a load torque that absorbs the spin inertia at once (driving-torque) "
                         "or follows the measured spin (measured-power, a negative torsional "
                         "damper of T0 / omega, ten times the critical damping of the "
                         "laboratory beam's torsion) needs a torsionally rigid shaft: use "
                         "exudyn-rigid, or a prescribed load torque"}),
}
RIGID_TORSION_FACTOR = 100.0  # GJ scale of the beam's "rigid" torsion (torsion mode x 10)
BEAM_THEORIES = ("timoshenko", "rayleigh", "euler-bernoulli")
# Limits of the shear-deformable element: (shear stiffness, bending rotary inertia) scales.
# x 100 shear leaves 1e-4 of the automotive shear shift; x 1e-3 rotary inertia leaves 4e-6.
# Larger factors (1e4, 1e-6) made the eigenproblem ill-conditioned (spurious lab modes).
_THEORY = {"timoshenko": (1.0, 1.0), "rayleigh": (100.0, 1.0), "euler-bernoulli": (100.0, 1e-3)}
DEFAULT_ELEMENTS = 32  # first bending frequency +0.14 % against the converged mesh
# Node of the spinning rigid bodies (cross, rigid shaft): Tait-Bryan angles with the spin as
# the last (body z) angle, which grows without bound while the first two stay within the
# joint angle plus the tilt (singular only at 90 deg). Not a rotation-vector node: Exudyn
# lets its rotation vector grow to |theta| = 2 pi, a singularity of the parametrization,
# and resets it there once every two revolutions. At that step the straight-joint spin,
# exactly 1, took a 5e-6 kick (full Newton), and modified Newton accepted a step that threw
# a quiet beam from 4e-8 m to 5e-4 m (docs/multibody.md, "Rotation parametrization").
SPINNING_NODE_TYPE = "RotationRxyz"

# local beam axis (x) -> shaft axis (z): columns are the node's local x, y, z in shaft axes
_BEAM_AXES = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


def _exudyn():
    import exudyn as exu

    return exu


@dataclass(frozen=True)
class Built:
    """Handles into one assembled Exudyn system."""

    SC: object
    mbs: object
    Omega: float
    T0: float
    drive_constraint: int
    end_marker: int
    shaft_body: int | None
    nodes: tuple
    sensors: dict
    length: float
    # inputs(mbs, t): sets the driving angle and the load for the step ending at t; the
    # system's pre-step function calls it (a replacement pre-step function must too)
    inputs: Callable
    # bearing="cross": the second cross-piece and the load shaft (rigid bodies), else None
    load_cross: int | None = None
    load_shaft: int | None = None
    axis_local: tuple = (0.0, 0.0, 1.0)  # the shaft axis in the end body's / node's frame
    # time -> load torque T_L (N m) applied in the step ending then (state-dependent laws)
    load_log: dict | None = None

    def shaft_output(self, var, where: str = "end", mbs=None):
        """Current ``var`` (an ``exu.OutputVariableType``) of the driven shaft at its
        bearing end (``"end"``) or at the joint (``"joint"``): the rigid body at z = l or 0,
        or the beam's last or first node. ``mbs``: the system a user function is given."""
        cur = _exudyn().ConfigurationType.Current
        mbs = self.mbs if mbs is None else mbs
        if self.shaft_body is not None:
            z = self.length if where == "end" else 0.0
            return np.asarray(mbs.GetObjectOutputBody(self.shaft_body, var, [0.0, 0.0, z], cur))
        node = self.nodes[-1] if where == "end" else self.nodes[0]
        return np.asarray(mbs.GetNodeOutput(node, var, cur))


class ExudynModel(BearingAndLoad):
    """The multibody machine for one case; :meth:`build` assembles it at (nu, Gamma).

    The machine's idealization is the case's (:attr:`ujoint.cases.Case.idealization`): the
    bearing law, the load law and direction, the shaft's torsion and material damping; a
    value this model does not implement is refused (:data:`IMPLEMENTS`, one line).

    ``shaft``: ``"rigid"`` or ``"beam"``; ``elements``: beam elements (even, >= 2);
    ``end``: ``"bearing"`` (the spring-damper bearing at z = l, law from the case),
    ``"pinned"`` (spherical joint at z = l) or ``"cross"`` (a second cardan cross to a load
    shaft on a fixed axis, which realizes the semitangential load from joints); the last two
    pin the end (beam only; see the module docstring and :meth:`reduced_equivalent`);
    ``cross_inertia``: kg m^2 (default 1 % of the shaft's polar inertia), also the second
    cross's; ``load_inertia``: the load shaft's (``"cross"`` only; default the shaft's polar
    inertia Jz);
    ``beam_theory``: ``"timoshenko"`` (default: the element as it is, shear-deformable with
    rotary inertia), ``"rayleigh"`` (shear removed: the paper's flexible model) or
    ``"euler-bernoulli"`` (shear and bending rotary inertia removed: eq 34).
    """

    def __init__(self, case: Case, shaft: str = "rigid", elements: int = DEFAULT_ELEMENTS,
                 end: str = "bearing", cross_inertia: float | None = None,
                 ramp_revolutions: float = 2.0, beam_theory: str = "timoshenko",
                 load_inertia: float | None = None):
        if shaft not in SHAFTS:
            raise InputError(f"shaft must be one of {SHAFTS}, got {shaft!r}")
        if end not in ENDS:
            raise InputError(f"end must be one of {ENDS}, got {end!r}")
        if (isinstance(elements, bool) or not isinstance(elements, (int, np.integer))
                or elements < 2 or elements % 2 or elements > 512):
            raise InputError(f"elements must be an even integer in 2..512 (a node at mid-span),"
                             f" got {elements!r}")
        if cross_inertia is not None and not (math.isfinite(cross_inertia) and cross_inertia > 0):
            raise InputError(f"cross_inertia must be finite and > 0, got {cross_inertia!r}")
        if not (math.isfinite(ramp_revolutions) and ramp_revolutions >= 0):
            raise InputError(f"ramp_revolutions must be finite and >= 0, got {ramp_revolutions!r}")
        if beam_theory not in BEAM_THEORIES:
            raise InputError(f"beam_theory must be one of {BEAM_THEORIES}, got {beam_theory!r}")
        if end in PINNED_ENDS and shaft != "beam":
            raise InputError(f"end {end!r} needs shaft 'beam' (exudyn-beam): a rigid shaft"
                             " held at O and at z = l has no lateral freedom left, and its axial"
                             " position at z = l would be constrained twice")
        if load_inertia is not None and end != "cross":
            raise InputError(f"load_inertia applies to end 'cross' only, not {end!r}")
        if load_inertia is not None and not (math.isfinite(load_inertia) and load_inertia > 0):
            raise InputError(f"load_inertia must be finite and > 0, got {load_inertia!r}")
        self.case = case
        self.shaft = shaft
        # the load law acts only under torque (checked in build): at rest, or at zero torque,
        # the machine is the same whatever the law
        IMPLEMENTS[shaft].check(self.name, case,
                                [f for f in IDEALIZATION_FIELDS if f != "load_law"])
        if end == "cross" and case.load != "semitangential":
            refuse(self.name, case, "load", case.load, "semitangential with end 'cross'",
                   "the second cross passes the load torque on from a load shaft of fixed "
                   "axis: what the shaft's end receives is on average semitangential")
        self.end = end
        self.bearing_law = case.bearing_law
        self.load_law = case.load_law
        # the direction the load torque is applied in: with the cross, on the load shaft
        # about its fixed axis (the shaft's end receives it semitangentially through joints)
        self.load_type = "axial" if end == "cross" else case.load
        self.load_inertia = (case.Jz if load_inertia is None else float(load_inertia)) \
            if end == "cross" else None
        self.material_damping_ratio = float(case.material_damping_ratio) if shaft == "beam" \
            else 0.0
        self.elements = int(elements)
        self.cross_inertia = 0.01 * case.Jz if cross_inertia is None else float(cross_inertia)
        self.ramp_revolutions = float(ramp_revolutions)
        self.beam_theory = beam_theory

    @property
    def name(self) -> str:
        return EXUDYN_RIGID if self.shaft == "rigid" else EXUDYN_BEAM

    def idealization(self):
        """The machine this model runs: the case's (with a pinned end there is no bearing,
        and the rigid shaft's torsion is the case's in its quasi-static limit)."""
        return self.case.idealization

    def describe(self) -> dict:
        d = {"shaft": self.shaft, "end": self.end, "idealization": self.case.idealization.as_dict(),
             "load_applied": self.load_type + (" force law" if self.load_type ==
                                               "semitangential" else ""),
             "cross_inertia_kg_m2": self.cross_inertia, "ramp_revolutions": self.ramp_revolutions}
        if self.load_law == "driving-torque":
            d["load_law_realization"] = ("speed-held driver; the load torque servoed every step "
                                         "so that the drive constraint's torque stays T0")
        if self.shaft == "beam":
            d.update(elements=self.elements, beam_theory=self.beam_theory)
            if self.case.torsion == "rigid":
                d["torsion_realization"] = f"GJ x {RIGID_TORSION_FACTOR:g}"
            if self.material_damping_ratio > 0:
                d.update(material_damping_ratio=self.material_damping_ratio,
                         kelvin_voigt_time_s=self.case.kelvin_voigt_time)
        if self.end == "cross":
            d.update(load_inertia_kg_m2=self.load_inertia, end_load="semitangential (mean)")
        return d

    def at_rest_twin(self) -> "ExudynModel":
        """The same machine with the fixed-axes bearing law: at rest both bearing laws
        linearize to the same springs (eqs 9-12 to first order), but the moving-axes law is
        a user-function force, which Exudyn's eigenvalue solver does not linearize."""
        if self.bearing_law == "fixed-axes" or self.end != "bearing":
            return self
        from copy import copy

        twin = copy(self)
        twin.case = self.case.with_idealization(bearing="fixed-axes")
        twin.bearing_law = "fixed-axes"
        return twin

    def reduced_equivalent(self) -> dict:
        """What a like-with-like reduced model needs beyond the case: ``end`` (``"bearing"``
        for the spring bearings, ``"pinned"`` for ``"pinned"`` and ``"cross"``), plus
        ``material_damping_ratio`` (the beam's zeta_m; 0 for the rigid shaft). E.g.
        ``reduced_models.make_model("fe", case, end=d["end"])``."""
        end = "pinned" if self.end in PINNED_ENDS else "bearing"
        return {"end": end, "material_damping_ratio": self.material_damping_ratio}

    # ------------------------------------------------------------------------------------
    def build(self, nu: float, gamma: float, initial=(0.0, 0.0),
              record_nodes: bool = False) -> Built:
        """Assemble the system at speed ratio ``nu`` (0 = at rest) and torque group ``gamma``.

        ``initial``: bearing-end angles (gamma0, beta0) in rad, a rigid turn of the shaft
        about O (the lateral perturbation). ``record_nodes`` (beam only): also a position
        and a velocity sensor on every beam node, stored internally (``sensors["_nodes_pos"]``,
        ``sensors["_nodes_vel"]``: lists of sensor numbers, node 0 at the joint)."""
        if record_nodes and self.shaft != "beam":
            raise InputError(f"record_nodes applies to exudyn-beam only, not {self.name}")
        if self.end in PINNED_ENDS and any(float(a) != 0.0 for a in initial):
            raise InputError(f"initial (a rigid turn of the shaft about O, got {initial!r}) is "
                             f"not admissible with end {self.end!r}: the end at z = l is "
                             "pinned; start a perturbation with an initial velocity instead "
                             "(simulate(..., initial_velocity=LateralModes.kick(...)))")
        exu = _exudyn()
        import exudyn.utilities as eu

        c = self.case
        Omega = float(nu) * c.omega0
        T0 = c.torque(gamma)
        if T0 != 0.0:
            IMPLEMENTS[self.shaft].check(self.name, c, ["load_law"])
        m = c.mass
        D = geo.driving_frame(c.alpha0, c.delta0)
        K, a1 = D[:, 2], D[:, 0]
        S = geo.shaft_frame(*initial)
        k = S[:, 2]
        C = geo.cross_frame(a1, k)
        r1, _, w = geo.joint_rates(Omega, K, a1, C[:, 1], k)
        omega_shaft = w * k
        omega_cross = Omega * K + r1 * a1

        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        ground = mbs.CreateGround(referencePosition=[0.0, 0.0, 0.0])

        # Driving shaft: inertia immaterial (speed prescribed); the shaft's, for scale.
        drive = mbs.CreateRigidBody(
            referencePosition=[0.0, 0.0, 0.0], referenceRotationMatrix=D,
            initialAngularVelocity=list(Omega * K),
            inertia=eu.RigidBodyInertia(mass=m, inertiaTensor=np.diag([c.J, c.J, c.Jz])),
            nodeType=exu.NodeType.RotationRxyz)
        mbs.CreateRevoluteJoint(itemNumbers=[ground, drive], position=[0.0, 0.0, 0.0],
                                axis=list(K))
        n_drive = mbs.GetObject(drive)["nodeNumber"]
        n_g = mbs.AddNode(eu.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
        m_g = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=n_g, coordinate=0))
        m_spin = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=n_drive, coordinate=5))
        # Rxyz angles with reference R = Rx Ry Rz: the z increment turns about local z = K.
        # offset = Omega t, set once per step by Built.inputs (not a user function)
        drive_cc = mbs.AddObject(eu.CoordinateConstraint(markerNumbers=[m_g, m_spin], offset=0.0))

        ic = self.cross_inertia
        cross = mbs.CreateRigidBody(
            referencePosition=[0.0, 0.0, 0.0], referenceRotationMatrix=C,
            initialAngularVelocity=list(omega_cross),
            inertia=eu.RigidBodyInertia(mass=0.01 * m, inertiaTensor=ic * np.eye(3)),
            nodeType=getattr(exu.NodeType, SPINNING_NODE_TYPE))
        mbs.CreateRevoluteJoint(itemNumbers=[drive, cross], position=[0.0, 0.0, 0.0],
                                axis=list(a1))

        if self.shaft == "rigid":
            parts = self._rigid_shaft(mbs, eu, exu, S, omega_shaft, cross, C[:, 1])
        else:
            parts = self._beam_shaft(mbs, eu, exu, S, omega_shaft, cross, C[:, 1])
        end_marker, axis_local, shaft_body, nodes = parts
        load_cross = load_shaft = None
        load_marker = end_marker
        if self.end == "cross":
            load_cross, load_shaft, load_marker = self._second_cross(
                mbs, eu, exu, ground, end_marker, C[:, 1], k, w)
        ref = {"T": 0.0, "log": {}}  # the load's magnitude and its history (see _inputs)
        load = self._load(mbs, eu, exu, load_marker, T0, ref)
        inputs = self._inputs(drive_cc, load, axis_local, Omega, T0, ref)
        mbs.SetPreStepUserFunction(lambda mbs_, t: inputs(mbs_, t) or True)
        built = Built(SC=SC, mbs=mbs, Omega=Omega, T0=T0, drive_constraint=drive_cc,
                      end_marker=end_marker, shaft_body=shaft_body, nodes=nodes, sensors={},
                      length=c.length, inputs=inputs, load_cross=load_cross,
                      load_shaft=load_shaft, axis_local=tuple(axis_local), load_log=ref["log"])
        ref["built"] = built
        self._bearing(mbs, eu, exu, ground, built)
        built.sensors.update(self._sensors(mbs, exu, drive_cc, shaft_body, nodes, cross))
        if load_shaft is not None:
            ovt = exu.OutputVariableType
            for key, body in (("load_omega", load_shaft), ("load_cross_omega", load_cross)):
                built.sensors[key] = mbs.AddSensor(eu.SensorBody(
                    bodyNumber=body, storeInternal=True, writeToFile=False,
                    outputVariableType=ovt.AngularVelocity))
        if record_nodes:
            ovt = exu.OutputVariableType
            for key, var in (("_nodes_pos", ovt.Position), ("_nodes_vel", ovt.Velocity)):
                built.sensors[key] = [mbs.AddSensor(eu.SensorNode(
                    nodeNumber=n, storeInternal=True, writeToFile=False, outputVariableType=var))
                    for n in nodes]
        mbs.Assemble()
        return built

    # ---- driven shaft variants -------------------------------------------------------------
    def _rigid_shaft(self, mbs, eu, exu, S, omega_shaft, cross, a2):
        c = self.case
        l, m = c.length, c.mass
        inertia = eu.RigidBodyInertia(
            mass=m, inertiaTensor=np.diag([m * l**2 / 12.0, m * l**2 / 12.0, c.Jz]),
            com=[0.0, 0.0, 0.5 * l], inertiaTensorAtCOM=True)
        body = mbs.CreateRigidBody(
            referencePosition=[0.0, 0.0, 0.0], referenceRotationMatrix=S,
            initialVelocity=[0.0, 0.0, 0.0], initialAngularVelocity=list(omega_shaft),
            inertia=inertia, nodeType=getattr(exu.NodeType, SPINNING_NODE_TYPE))
        mbs.CreateRevoluteJoint(itemNumbers=[cross, body], position=[0.0, 0.0, 0.0],
                                axis=list(a2))
        end = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, l]))
        return end, np.array([0.0, 0.0, 1.0]), body, ()

    def section_stiffness(self) -> tuple[float, float, float, float]:
        """(EA, kGA, GJ, EI) of the beam's section (N, N, N m^2, N m^2) under the model's
        beam theory: Rayleigh's shear removed by a stiff kGA, the paper's rigid torsion by a
        stiff GJ. The Newton floor (:func:`multibody.simulate.roundoff_floor`) reads it."""
        c = self.case
        shear, _ = _THEORY[self.beam_theory]
        EA = c.youngs_modulus * c.area
        kGA = shear * c.shear_correction * c.shear_modulus * c.area
        # "rigid" torsion (the paper's): GJ x RIGID_TORSION_FACTOR, the torsion mode 10 x higher
        GJ = c.torsional_stiffness * (RIGID_TORSION_FACTOR if c.torsion == "rigid" else 1.0)
        return EA, kGA, GJ, c.bending_stiffness

    def _beam_shaft(self, mbs, eu, exu, S, omega_shaft, cross, a2):
        c = self.case
        n, l = self.elements, c.length
        R = S @ _BEAM_AXES
        rotvec = list(eu.RotationMatrix2RotationVector(R))
        w_local = list(R.T @ omega_shaft)
        nodes = []
        for i in range(n + 1):
            p = S @ np.array([0.0, 0.0, l * i / n])
            v = np.cross(omega_shaft, p)
            nodes.append(mbs.AddNode(eu.NodeRigidBodyRotVecLG(
                referenceCoordinates=list(p) + rotvec,
                initialVelocities=list(v) + w_local)))
        sec = exu.BeamSection()
        _, rotary = _THEORY[self.beam_theory]
        EA, kGA, GJ, EI = self.section_stiffness()
        sec.stiffnessMatrix = np.diag([EA, kGA, kGA, GJ, EI, EI])
        jp = c.polar_inertia_per_length
        sec.inertia = np.diag([jp, 0.5 * jp * rotary, 0.5 * jp * rotary])
        sec.massPerLength = c.mass_per_length
        for i in range(n):
            mbs.AddObject(eu.ObjectBeamGeometricallyExact(
                nodeNumbers=[nodes[i], nodes[i + 1]], length=l / n, sectionData=sec))
        if self.material_damping_ratio > 0:
            self._material_damping(mbs, eu, nodes, EI * c.kelvin_voigt_time / (l / n))
        root = mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nodes[0]))
        mbs.CreateRevoluteJoint(itemNumbers=[cross, root], position=[],
                                axis=list(a2))
        end = mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nodes[-1]))
        return end, np.array([1.0, 0.0, 0.0]), None, tuple(nodes)

    @staticmethod
    def _material_damping(mbs, eu, nodes, d):
        """Kelvin-Voigt bending damping of every element (see the module docstring): a
        damper ``d = EI mu / h`` on the bending components (node-local y, z; local x is the
        beam axis) of the relative angular velocity of the element's nodes, in the first
        node's frame; no stiffness, no translational, torsional or axial part."""
        damping = np.diag([0.0, 0.0, 0.0, 0.0, d, d])
        markers = [mbs.AddMarker(eu.MarkerNodeRigid(nodeNumber=nd)) for nd in nodes]
        for i in range(len(nodes) - 1):
            mbs.AddObject(eu.ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[markers[i], markers[i + 1]], stiffness=np.zeros((6, 6)),
                damping=damping))

    def _second_cross(self, mbs, eu, exu, ground, end_marker, b2, k, w):
        """``bearing="cross"``: the second cross-piece and the load shaft at z = l (see the
        module docstring). ``b2``: the shaft-side arm (the first cross's a2, in phase);
        ``k``: the shaft axis (e_z: no initial tilt with a pinned end); ``w``: the driven
        shaft's initial spin rate. Returns (cross body, load shaft body, load marker)."""
        c = self.case
        l, m = c.length, c.mass
        p = [0.0, 0.0, l]
        b2 = np.asarray(b2, dtype=float)
        b1 = geo.unit(np.cross(b2, k))  # the load-shaft arm, perpendicular to b2 and the axis
        C2 = geo.cross_frame(b1, k)  # columns b1, b2, k: spin as the node's last angle
        cross2 = mbs.CreateRigidBody(
            referencePosition=p, referenceRotationMatrix=C2,
            initialVelocity=[0.0, 0.0, 0.0], initialAngularVelocity=list(w * k),
            inertia=eu.RigidBodyInertia(mass=0.01 * m,
                                        inertiaTensor=self.cross_inertia * np.eye(3)),
            nodeType=getattr(exu.NodeType, SPINNING_NODE_TYPE))
        mbs.CreateRevoluteJoint(itemNumbers=[cross2, end_marker], position=[], axis=list(b2))
        shaft2 = mbs.CreateRigidBody(
            referencePosition=p, referenceRotationMatrix=np.eye(3),
            initialVelocity=[0.0, 0.0, 0.0], initialAngularVelocity=list(w * k),
            inertia=eu.RigidBodyInertia(mass=0.01 * m,
                                        inertiaTensor=self.load_inertia * np.eye(3)),
            nodeType=getattr(exu.NodeType, SPINNING_NODE_TYPE))
        mbs.CreateRevoluteJoint(itemNumbers=[shaft2, cross2], position=p, axis=list(b1))
        mbs.CreateRevoluteJoint(itemNumbers=[ground, shaft2], position=p, axis=[0.0, 0.0, 1.0])
        marker = mbs.AddMarker(eu.MarkerBodyRigid(bodyNumber=shaft2, localPosition=[0.0, 0.0, 0.0]))
        return cross2, shaft2, marker

    # ---- sensors -------------------------------------------------------------------------------
    def _sensors(self, mbs, exu, drive_cc, body, nodes, cross):
        import exudyn.utilities as eu

        ovt = exu.OutputVariableType
        l = self.case.length
        s = {"torque": mbs.AddSensor(eu.SensorObject(objectNumber=drive_cc, storeInternal=True,
                                                      writeToFile=False, outputVariableType=ovt.Force))}
        if body is not None:
            def at(z, var):
                return mbs.AddSensor(eu.SensorBody(bodyNumber=body, localPosition=[0.0, 0.0, z],
                                                   storeInternal=True, writeToFile=False,
                                                   outputVariableType=var))
            s.update(end=at(l, ovt.Position), mid=at(0.5 * l, ovt.Position),
                     end_v=at(l, ovt.Velocity), spin=at(l, ovt.AngularVelocityLocal),
                     com_v=at(0.5 * l, ovt.Velocity), omega=at(0.0, ovt.AngularVelocity))
            spin_axis = 2
        else:
            def node(i, var):
                return mbs.AddSensor(eu.SensorNode(nodeNumber=nodes[i], storeInternal=True,
                                                   writeToFile=False, outputVariableType=var))
            # spin at the joint end: the bearing end adds the torsional vibration, whose
            # rate is large (torsion mode ~1e4 rad/s) even for micro-radian twists
            s.update(end=node(-1, ovt.Position), mid=node(len(nodes) // 2, ovt.Position),
                     end_v=node(-1, ovt.Velocity), spin=node(0, ovt.AngularVelocityLocal))
            spin_axis = 0
        s["cross_omega"] = mbs.AddSensor(eu.SensorBody(bodyNumber=cross, storeInternal=True,
                                                       writeToFile=False,
                                                       outputVariableType=ovt.AngularVelocity))
        s["_spin_axis"] = spin_axis
        return s


def start_state(model, gamma0: float, beta0: float) -> tuple:
    """A run starts from the bearing-end angles themselves (:func:`.simulate.simulate`)."""
    return (float(gamma0), float(beta0))
