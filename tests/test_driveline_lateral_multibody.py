"""The multibody driveline whose intermediate shaft bends (multibody/driveline_lateral.py):
its strobed multipliers against a known linear map, and its combination zone against the
reduced family's (reduced_models/driveline_lateral.py), the other model of the machine."""

import math

import numpy as np
import pytest
from chains import HEAD, RANGE, joint, shaft

from comparisons.checks.driveline.combination import _identified
from multibody.driveline_lateral import ExudynLateral, dmd_multipliers, multipliers
from reduced_models.frequencies import natural_frequencies
from reduced_models.stability import floquet, zones
from ujoint import models
from ujoint.driveline_case import load_driveline, parse_driveline
from ujoint.errors import InputError


def test_the_strobed_map_of_a_known_linear_system():
    """Deviations strobed from y_(k+1) = M y_k, observed through a fixed matrix with one
    quiet column: the
    multipliers are M's eigenvalues to round-off, each with its share in the columns named
    bending."""
    rng = np.random.default_rng(1)
    mu = np.array([1.003 * np.exp(0.9j), 0.999 * np.exp(2.1j), 0.98 * np.exp(0.3j)])
    blocks = [abs(m) * np.array([[math.cos(np.angle(m)), -math.sin(np.angle(m))],
                                 [math.sin(np.angle(m)), math.cos(np.angle(m))]]) for m in mu]
    A = np.zeros((6, 6))
    for k, b in enumerate(blocks):
        A[2 * k:2 * k + 2, 2 * k:2 * k + 2] = b
    T = rng.normal(size=(6, 6))
    M = T @ A @ np.linalg.inv(T)
    y = [rng.normal(size=6)]
    for _ in range(120):
        y.append(M @ y[-1])
    C = np.zeros((7, 6))
    C[:6] = np.eye(6)
    C[6] = 1e-9  # hardly excited: dropped
    Z = np.array(y) @ C.T
    found, residual, share = dmd_multipliers(Z, bending=np.array([1, 1, 0, 0, 0, 0, 0], bool))
    want = np.concatenate([mu, mu.conj()])
    assert len(found) == 6 and residual < 1e-10
    for m in want:
        assert np.min(np.abs(found - m)) < 1e-9
    assert np.all((share > 0.0) & (share < 1.0))


def test_bad_options_are_refused():
    d = load_driveline("propshaft-z")
    with pytest.raises(InputError, match="elements"):
        ExudynLateral(d, elements=1)
    with pytest.raises(InputError, match="steps_per_rev must be even"):
        ExudynLateral(d, steps_per_rev=401)
    with pytest.raises(InputError, match="ramp"):
        ExudynLateral(d, ramp=0.5)
    one = parse_driveline(HEAD + joint(3.0) + shaft("s", 0.6, 0.02, 0.0, "rigid")
                          + '[load]\nkind = "inertia"\ninertia = 0.1\n' + RANGE, "one.toml")
    with pytest.raises(InputError, match="one.toml: model exudyn-driveline-lateral: no shaft"):
        ExudynLateral(one)


def test_the_multibody_combination_zone_grows_as_the_reduced_one():
    """The Z propeller shaft in both families (8 beam elements, 60 strobed revolutions).
    1 % below the reduced zone the multibody driveline's torsional mode (the chain on its
    coupling) is the reduced chain's with its shafts' torsion continuous (16 elements: the
    beam's torsion is distributed; one element puts it 1.2e-3 low) to 1e-3; at its own zone's centre (the mean of its
    torsional and forward-whirl frequencies; its 8-element beam is about 2 % stiff) its
    growth is the reduced model's at its centre to 10 % (the joints couple the two the same
    way); the strobed map fits the run to 1e-3."""
    d = load_driveline("propshaft-z")
    g = d.gamma_max
    m = models.make("driveline-lateral", d)
    z = zones(m, g, 0.58, 0.60, n_scan=41).intervals[0]
    g_r = 2.0 * math.log(floquet(m, z.centre, g).spectral_radius[0])
    e = ExudynLateral(d, elements=8)
    below = multipliers(e, 0.99 * z.centre, g, revolutions=60)
    assert below.error_estimate < 1e-3
    mu, share = below.multipliers, below.mode_share
    nu_t = natural_frequencies(models.make("driveline-torsion", d, segments=16)).nu_n[0]
    tors = _identified(mu[share < 0.5], below.nu, nu_t, 1)[0]
    assert tors == pytest.approx(nu_t, rel=1e-3)
    whirl = max(_identified(mu[share >= 0.5], below.nu, m.spans[0].nu_n[0], 2))
    assert 1.0 < whirl / m.spans[0].nu_n[0] < 1.04
    at = multipliers(e, 0.5 * (tors + whirl), g, revolutions=60)
    assert at.growth_per_revolution[0] == pytest.approx(g_r, rel=0.1)
    # the pair that leaves the unit circle: moduli rho and 1 / rho (undamped)
    assert np.min(np.abs(np.abs(at.multipliers) * abs(at.multipliers[0]) - 1.0)) < 1e-4


def test_identified_frequencies_stay_near_the_mode_sought():
    """A multiplier of the period pi / Omega at angle pi nu_x / nu reads back as nu_x; an
    alias of another mode farther than the band (a spindle's whirl read at 1.27 for one at
    rest at 1.00) is not taken for the mode sought."""
    nu = 0.45
    mu = np.exp(1j * math.pi * np.array([1.01, 1.27]) / nu)
    assert _identified(mu[:1], nu, 1.0, 2) == pytest.approx([1.01], rel=1e-12)
    assert _identified(mu[1:], nu, 1.0, 2) == []


def test_a_run_newton_fails_is_repeated_at_finer_steps(monkeypatch):
    """Exudyn's own step halving moved the strobes off their times (they are read by step
    index), so it is off: a run whose Newton fails is repeated at twice the steps, both kicks
    at the steps the harder one needed, and says so where every refinement fails."""
    import exudyn as exu

    import multibody.driveline_lateral as DL
    from multibody.driveline import _settings
    from ujoint.errors import SolverError

    assert _settings(exu, 1.0, 10).timeIntegration.adaptiveStep is False
    e = ExudynLateral(load_driveline("propshaft-z"), elements=4, steps_per_rev=200, ramp=1.0)
    real = DL.ExudynLateral._strobed_run
    tried = []

    def fails_coarse(self, nu, gamma, revolutions, kick, spr):
        tried.append((kick > 0, spr))
        if spr < (400 if kick > 0 else 800):
            raise SolverError(f"Newton failed at {spr}")
        return real(self, nu, gamma, revolutions, kick, spr)

    monkeypatch.setattr(DL.ExudynLateral, "_strobed_run", fails_coarse)
    r = multipliers(e, 0.3, 0.0, revolutions=3)
    assert r.settings["steps_per_rev"] == 800
    assert tried == [(True, 200), (True, 400), (False, 400), (False, 800), (True, 800)]
    monkeypatch.setattr(DL.ExudynLateral, "_strobed_run",
                        lambda *a: (_ for _ in ()).throw(SolverError("Newton failed")))
    with pytest.raises(SolverError, match="from 200 steps a revolution, doubled 2 times"):
        e.strobes(0.3, 0.0, 3)
