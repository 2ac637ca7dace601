"""The integrator's numerical damping per mode (multibody/integrator.py) and its bound.

References: an undamped mass on a spring integrated by Exudyn itself (the decay it shows is
the integrator's and nothing else's), the spectral radius at infinite frequency
(generalized-alpha is built to have ``rho_inf`` there), and the two measurements of the beam
quoted in docs/multibody.md (0.0074 per revolution for the laboratory's pair near 18.4 at
rho_inf 0.8, 32 steps per period, nu = 0.08; 0.45 /s for the second bending pair at the
default step, 8 per period, nu = 0.02)."""

import math

import numpy as np
import pytest

from multibody import integrator


def _exudyn_oscillator_decay(rho_inf, steps_per_period, periods=40):
    """ln(amplitude ratio) per period of an undamped 1-dof mass-spring in Exudyn."""
    import exudyn as exu
    import exudyn.utilities as eu

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    k, m = 1.0e4, 1.0
    n = mbs.AddNode(eu.NodePoint(referenceCoordinates=[0.0, 0.0, 0.0],
                                 initialCoordinates=[1e-3, 0.0, 0.0]))
    mbs.AddObject(eu.MassPoint(mass=m, nodeNumber=n))
    ground = mbs.AddObject(eu.ObjectGround())
    mg = mbs.AddMarker(eu.MarkerBodyPosition(bodyNumber=ground))
    mn = mbs.AddMarker(eu.MarkerNodePosition(nodeNumber=n))
    mbs.AddObject(eu.CartesianSpringDamper(markerNumbers=[mg, mn], stiffness=[k, k, k],
                                           damping=[0.0, 0.0, 0.0]))
    sens = [mbs.AddSensor(eu.SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False,
                                        outputVariableType=var))
            for var in (exu.OutputVariableType.Position, exu.OutputVariableType.Velocity)]
    mbs.Assemble()
    T = 2 * math.pi / math.sqrt(k / m)
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = periods * T
    s.timeIntegration.numberOfSteps = periods * steps_per_period
    s.timeIntegration.generalizedAlpha.spectralRadius = rho_inf
    s.timeIntegration.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = T / steps_per_period * (1 - 1e-9)
    exu.SolveDynamic(mbs, s)
    x = np.asarray(mbs.GetSensorStoredData(sens[0]))[:, 1]
    v = np.asarray(mbs.GetSensorStoredData(sens[1]))[:, 1]
    # amplitude from the energy at every step, x^2 + (v / omega)^2, averaged over the first
    # and the last period (a sampled peak would miss the amplitude by the sampling)
    amp = np.sqrt(x**2 + (v / math.sqrt(k / m))**2)
    a0 = np.mean(amp[:steps_per_period])
    a1 = np.mean(amp[-steps_per_period:])
    return math.log(a1 / a0) / (periods - 1)


@pytest.mark.parametrize("rho, steps", [(0.8, 8), (0.8, 16), (0.5, 16)])
def test_decay_matches_exudyns_own_oscillator(rho, steps):
    """The closed form's decay per period against Exudyn's: 10 % (the peak of a sampled
    sinusoid misses its amplitude by the sampling; the decay is measured over 40 periods)."""
    want = integrator.decay_per_step(2 * math.pi / steps, rho) * steps
    got = _exudyn_oscillator_decay(rho, steps)
    assert got == pytest.approx(want, rel=0.1), (got, want)


def test_infinite_frequency_and_zero_frequency_limits():
    """|lambda| -> rho_inf as omega h -> infinity; no decay as omega h -> 0."""
    for rho in (0.5, 0.8, 0.98):
        assert math.exp(integrator.decay_per_step(1e5, rho)) == pytest.approx(rho, rel=1e-3)
        assert abs(integrator.decay_per_step(1e-3, rho)) < 1e-12


def test_the_beams_measured_damping():
    """docs/multibody.md: 0.0074 per revolution at rho_inf 0.8, 32 steps per period, 230
    periods per revolution (the pair near 18.4 at nu = 0.08); 0.45 /s at 8 steps per period
    of the second bending pair (nu_n 5.07) at nu = 0.02, laboratory (Omega0 283.6 rad/s):
    the beam's integration reached those values (0.45 measured on a fit, 10 %)."""
    per_rev = -integrator.decay_per_step(2 * math.pi / 32, 0.8) * 32 * 230
    assert per_rev == pytest.approx(0.0074, rel=0.01)
    per_s = -integrator.decay_per_step(2 * math.pi / 8, 0.8) * 8 * 5.07 * 283.57 / (2 * math.pi)
    assert per_s == pytest.approx(0.45, rel=0.12)


def test_bounded_keeps_every_mode_below_its_share():
    """A fake two-mode basis: the chosen settings keep each mode's numerical decay below 5 %
    of its physical decay, and a basis that asks for it gets more steps."""
    from types import SimpleNamespace

    case = SimpleNamespace(cx=1e-3, cy=1e-3, material_damping_ratio=0.0, omega0=283.57)
    Omega = 0.08 * case.omega0
    basis = SimpleNamespace(modes=None, end_matrix=np.array([[1.0, 0.0], [0.0, 1.0]]),
                            modal_mass=np.array([0.02, 0.02]),
                            omega=np.array([1.56, 18.4]) * case.omega0)
    rho, steps, est = integrator.bounded(basis, case, Omega, 7360)
    assert est["largest_share"] <= integrator.SHARE
    num = integrator.numerical_decay_per_rev(basis.omega, steps, Omega, rho)
    phys = integrator.physical_decay_per_rev(basis, case, Omega)
    assert np.all(num <= integrator.SHARE * phys)
    # at rho_inf 0.8 the same steps would not do
    assert np.any(integrator.numerical_decay_per_rev(basis.omega, 7360, Omega, 0.8)
                  > integrator.SHARE * phys)
