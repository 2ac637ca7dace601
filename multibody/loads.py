"""The bearing at z = l and the load torque of the Exudyn machine (a part of
:class:`.model.ExudynModel`, which inherits them): the spring-damper bearing of either law
(fixed axes: Exudyn's Cartesian spring-damper; moving axes, eqs 9-12: a force user function),
a pinned end, and the load torque of every law and direction (prescribed, servoed to the
driving torque of eq 18, or measured power), set once per step by the pre-step function.

The methods read the model's settings (``case``, ``end``, ``bearing_law``, ``load_law``,
``load_type``, ``ramp_revolutions``, ``name``) and take the Exudyn modules as arguments, so
importing this module does not import Exudyn.
"""

from __future__ import annotations

import math

import numpy as np

from ujoint.errors import InputError

from . import geometry as geo


class BearingAndLoad:
    """The bearing and load of :class:`.model.ExudynModel` (see the module docstring)."""

    def _bearing(self, mbs, eu, exu, ground, built):
        c = self.case
        end_marker = built.end_marker
        l = c.length
        if self.end == "cross":  # the end is held by the second cross (_second_cross)
            return
        g_marker = mbs.AddMarker(eu.MarkerBodyPosition(bodyNumber=ground,
                                                       localPosition=[0.0, 0.0, l]))
        if self.end == "pinned":  # spherical joint: every translation fixed, rotations free
            mbs.AddObject(eu.ObjectJointSpherical(markerNumbers=[g_marker, end_marker],
                                                  constrainedAxes=[1, 1, 1]))
            return
        if self.bearing_law == "fixed-axes":
            mbs.AddObject(eu.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[g_marker, end_marker], stiffness=[c.kx, c.ky, 0.0],
                damping=[c.cx, c.cy, 0.0]))
            return
        ovt = exu.OutputVariableType

        def paper_force(mbs_, t, load):
            p = built.shaft_output(ovt.Position, mbs=mbs_)
            v = built.shaft_output(ovt.Velocity, mbs=mbs_)
            r = float(np.linalg.norm(p))
            kk = p / r
            kd = (v - (v @ kk) * kk) / r
            g, b = geo.angles_from_axis(kk)
            cg, sg, cb, sb = math.cos(g), math.sin(g), math.cos(b), math.sin(b)
            gd = -kd[1] / cg
            bd = (kk[2] * kd[0] - kk[0] * kd[2]) / (kk[0] ** 2 + kk[2] ** 2)
            i2 = np.array([cb, 0.0, -sb])
            j2 = np.array([sb * sg, cg, cb * sg])
            fi = -c.kx * l * sb - c.cx * l * bd * cg
            fj = c.ky * l * sg * cb + c.cy * l * gd
            return list(fi * i2 + fj * j2)

        mbs.AddLoad(eu.LoadForceVector(markerNumber=end_marker, loadVector=[0.0, 0.0, 0.0],
                                       loadVectorUserFunction=paper_force))

    def load_torque(self, t, Omega: float, T0: float, built=None):
        """T_L(t), N m, arrays allowed: ``T0 s(t) q(t)`` for the prescribed laws (``s`` the
        ramp, ``q = 1 / p2`` for nominal-power, 1 for constant); for the laws that depend on
        the state (driving-torque, measured-power), the values the run applied, from
        ``built.load_log`` (at the run's step times)."""
        t = np.asarray(t, dtype=float)
        if T0 == 0.0:
            return np.zeros_like(t)
        if self.load_law in ("driving-torque", "measured-power"):
            if built is None or not built.load_log:
                raise InputError(f"{self.name}: the {self.load_law} load torque depends on the "
                                 "state; pass the run's built system (its load_log)")
            times = np.array(sorted(built.load_log))
            values = np.array([built.load_log[k] for k in times])
            return np.interp(t, times, values)
        s = self._ramp(t, Omega)
        if self.load_law == "nominal-power":
            return T0 * s / geo.nominal_speed_ratio(Omega * t, self.case.alpha0, self.case.delta0)
        return T0 * s

    def _ramp(self, t, Omega):
        t_r = self._ramp_time(Omega)
        return np.where(t >= t_r, 1.0, 0.5 * (1.0 - np.cos(np.pi * t / max(t_r, 1e-300))))

    def _ramp_time(self, Omega):
        return 2.0 * math.pi * self.ramp_revolutions / Omega if Omega > 0 else 0.0

    def _direction(self):
        """(kind, state_dependent): how the load torque's direction is applied."""
        return self.load_type, self.load_type == "semitangential" or \
            self.load_law == "measured-power"

    def _load(self, mbs, eu, exu, marker, T0, ref):
        """The load torque, zero until :meth:`_inputs` sets it (None without load).

        Follower and axial loads of a prescribed or servoed magnitude are a torque vector set
        once per step (body-fixed about the shaft's own axis, or global about z). The
        semitangential force law ``-T_L (k + z) / (1 + k . z)`` and the measured-power law
        (``T_L = T0 s Omega / (w . d)``) depend on the current state: a user function of the
        end's orientation and angular velocity, evaluated with the state of every Newton
        iteration."""
        if T0 == 0.0:
            return None
        kind, state_dependent = self._direction()
        if not state_dependent:
            return mbs.AddLoad(eu.LoadTorqueVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.0],
                                                   bodyFixed=kind == "follower"))
        ovt = exu.OutputVariableType
        ez = np.array([0.0, 0.0, 1.0])
        measured = self.load_law == "measured-power"

        def torque(mbs_, t, load):
            built = ref["built"]
            R = built.shaft_output(ovt.RotationMatrix, mbs=mbs_).reshape(3, 3)
            k = R @ np.asarray(built.axis_local)
            d = k if kind == "follower" else ez if kind == "axial" else (k + ez) / (1.0 + k[2])
            T = ref["T"]
            if measured:  # ref["T"] holds T0 s(t) Omega
                T = T / float(built.shaft_output(ovt.AngularVelocity, mbs=mbs_) @ d)
                ref["log"][t] = T
            return list(-T * d)

        return mbs.AddLoad(eu.LoadTorqueVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.0],
                                               bodyFixed=False, loadVectorUserFunction=torque))

    def _inputs(self, drive_cc, load, axis_local, Omega, T0, ref):
        """Time-dependent inputs of a step ending at t: the driving angle Omega t (offset of
        the spin constraint) and the load torque.

        Set once per step from the pre-step function rather than by Exudyn user functions:
        Exudyn evaluates every load and constraint of a step at its end time, the time the
        pre-step function receives, so the values are the same (bit-identical results), and
        the ~10 user-function calls per step (measured: 2.8 load, 6.6 offset) become one.

        ``driving-torque`` (eq 18: the driving torque stays T0 at constant driving speed) is
        realized by a servo on the load: after each step the drive constraint's torque
        ``T_d`` is read, the load that would have made it ``T0 s`` is
        ``T* = T_L + (T0 s - T_d) / p2`` (``dT_d / dT_L`` is the speed ratio for a joint of
        negligible inertia), and the next step's load is ``T*`` extrapolated linearly from
        the last two steps (residual second order in the step; ``simulate`` reports the
        largest ``|T_d - T0| / T0`` after the ramp)."""
        kind, state_dependent = self._direction()
        axis = axis_local if kind == "follower" else (0.0, 0.0, 1.0)
        ax, ay, az = (-float(x) for x in axis)
        t_r = self._ramp_time(Omega)
        ratio = geo.speed_ratio_function(self.case.alpha0, self.case.delta0)
        law = self.load_law
        import exudyn as exu

        ovt = exu.OutputVariableType
        servo = {"prev": None, "star": []}  # (t, T_L) of the last step; past T* values

        def ramp(t):
            return 1.0 if t >= t_r else 0.5 * (1.0 - math.cos(math.pi * t / t_r))

        def inputs(mbs_, t):
            mbs_.SetObjectParameter(drive_cc, "offset", Omega * t)
            if load is None:
                return
            s = ramp(t)
            if law == "nominal-power":
                T = T0 * s / ratio(Omega * t)
            elif law == "constant":
                T = T0 * s
            elif law == "measured-power":
                T = T0 * s * Omega  # divided by the measured spin in the load's user function
            else:  # driving-torque: the servo
                prev = servo["prev"]
                if prev is not None and prev[0] > 0.0:
                    tp, Tp = prev
                    Td = -float(np.ravel(mbs_.GetObjectOutput(drive_cc, ovt.Force))[0])
                    servo["star"] = (servo["star"] + [Tp + (T0 * ramp(tp) - Td)
                                                      / ratio(Omega * tp)])[-2:]
                star = servo["star"]
                T = (2.0 * star[-1] - star[-2] if len(star) == 2 else
                     star[-1] if star else T0 * s / ratio(Omega * t))
                servo["prev"] = (t, T)
            ref["T"] = T
            if law == "driving-torque":
                ref["log"][t] = T
            if not state_dependent:
                mbs_.SetLoadParameter(load, "loadVector", [T * ax, T * ay, T * az])
        return inputs
