"""The growth measured on a time response (comparisons.growth) against a signal whose
multipliers are known in closed form."""

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from comparisons.growth import measured_growth


def _signal(a, omega, b, revolutions=160, noise=1e-6, seed=0, real=False, offset=0.0):
    """U, V: a growing oscillation e^(a tau) (cos, sin)(omega tau) (``real``: a real
    multiplier, e^(a tau) times a pi-periodic shape, as in a principal zone) plus a
    decaying one e^(-b tau) at another frequency, relative noise and a constant ``offset``:
    the growing multiplier per period pi is e^(a pi) in modulus."""
    tau = np.linspace(0.0, 2 * math.pi * revolutions, int(64 * revolutions) + 1)
    grow = 1e-5 * np.exp(a * tau)
    fade = 1e-5 * np.exp(-b * tau)
    if real:
        U = grow * (np.cos(2 * tau) + 0.3) + fade * np.cos(0.37 * tau) + offset
        V = grow * (0.6 * np.sin(2 * tau) - 0.2) + 0.5 * fade * np.sin(0.37 * tau) + offset
    else:
        U = grow * np.cos(omega * tau) + fade * np.cos(0.37 * tau)
        V = grow * np.sin(omega * tau) + 0.5 * fade * np.sin(0.37 * tau)
    rng = np.random.default_rng(seed)
    env = grow + fade
    U = U + noise * env * rng.standard_normal(U.size)
    V = V + noise * env * rng.standard_normal(V.size)
    return SimpleNamespace(tau=tau, revolutions=tau / (2 * math.pi), outputs={"U@1": U, "V@1": V})


@pytest.mark.parametrize("a", [0.006, 0.02])
def test_growth_of_a_response_that_grows_150_fold(a):
    """Over many e-folds the growing mode dominates the last periods; every period must
    weigh the same, or the noise directions give spurious multipliers (seen on Exudyn
    runs: 0.094 per revolution against an envelope growing at 0.038)."""
    r = _signal(a, omega=0.8, b=0.003)
    m = measured_growth(r)
    assert m.growth_per_revolution == pytest.approx(2 * math.pi * a, rel=2e-3)


def test_decay_is_measured_too():
    r = _signal(-0.004, omega=0.8, b=0.01, revolutions=60)
    assert measured_growth(r).growth_per_revolution == pytest.approx(-2 * math.pi * 0.004, rel=1e-2)


@pytest.mark.slow  # 20 s of Exudyn; the weighting is shown on the synthetic signals above
def test_a_long_exudyn_run_in_a_principal_zone():
    """The case that showed it: examples/my_driveline.toml, principal nu2 zone, 158
    revolutions of exudyn-rigid (envelope growth 0.038 per revolution, like Floquet); the
    unweighted fit gave 0.094."""
    from comparisons.points import growth_gamma, straight
    from comparisons.runs import simulate_run
    from comparisons.validate import growth_revolutions, growth_run
    from multibody import make_model
    from reduced_models import RigidLinear
    from reduced_models.stability import floquet
    from ujoint.cases import load_case

    case = straight(load_case(str(Path(__file__).parents[1] / "examples" / "my_driveline.toml")))
    nu, g = 0.17403, growth_gamma(case)
    ref = float(floquet(RigidLinear(case), nu, g).growth_per_revolution()[0])
    r = simulate_run(growth_run(make_model("exudyn-rigid", case), nu, g,
                                 growth_revolutions(ref)))
    assert measured_growth(r).growth_per_revolution == pytest.approx(ref, rel=0.01)
