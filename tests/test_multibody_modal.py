"""Mode-resolved growth of the Exudyn beam (:mod:`multibody.modal`) and the load type.

Expected values come from outside the code under test: a synthetic response built from two
at-rest shapes with known exponential growth, and the definitions of the two load types
(identical without torque, different with it). Runs are short (8 elements, 3 revolutions).
"""

import math

import numpy as np
import pytest

from multibody import make_model
from multibody.modal import lateral_modes, modal_coordinates, pair_growth, run_growth
from multibody.simulate import simulate
from ujoint.errors import InputError


@pytest.fixture(scope="module")
def straight(mb_lab):
    return mb_lab.replace(alpha0=0.0, delta0=0.0)


@pytest.fixture(scope="module")
def modes8(straight):
    return lateral_modes(make_model("exudyn-beam", straight, elements=8))


def test_lateral_modes_are_the_at_rest_pairs(modes8):
    m = modes8
    assert set(m.kind) == {"x-plane", "y-plane"}
    for k in (0, 1, 2):
        idx = m.pair(k)
        assert sorted(m.kind[i] for i in idx) == ["x-plane", "y-plane"]
    # bearing pair sqrt(K~) (0.0665 / 0.1195), first bending pair near 1.60 at 8 elements
    assert m.nu_n[m.pair(0)] == pytest.approx([0.06647, 0.11952], rel=1e-3)
    assert np.all((m.nu_n[m.pair(1)] > 1.55) & (m.nu_n[m.pair(1)] < 1.62))
    # each shape lies in its plane, scaled to a largest node displacement of 1 m
    for j, kind in enumerate(m.kind):
        own, other = (m.u[j], m.v[j]) if kind == "x-plane" else (m.v[j], m.u[j])
        assert np.max(np.hypot(m.u[j], m.v[j])) == pytest.approx(1.0)
        assert np.max(np.abs(other)) < 1e-6 * np.max(np.abs(own))


def test_projection_and_fit_recover_known_growth(modes8):
    """Node histories made from the bearing x-plane shape (decaying, sigma = -0.3 /s) and the
    first bending y-plane shape (growing, sigma = +1.2 /s): the projection returns the two
    coordinates (1e-9 of their size) and the fit the two rates to 1e-6 /s (a carrier whose
    energy is exactly exp(2 sigma t)); with the true derivative and the band filter the
    rates are within 1e-3 /s (the envelope's ripple of sigma / omega)."""
    m = modes8
    jb = [j for j in m.pair(0) if m.kind[j] == "x-plane"][0]
    j1 = [j for j in m.pair(1) if m.kind[j] == "y-plane"][0]
    sig = {jb: -0.3, j1: 1.2}
    amp = {jb: 2e-6, j1: 1e-8}
    t = np.arange(0.0, 6.0, 2.5e-4)
    q = np.zeros((len(m.omega), t.size))
    qd_carrier, qd_true = np.zeros_like(q), np.zeros_like(q)
    for j in (jb, j1):
        w, s, a = m.omega[j], sig[j], amp[j]
        e = a * np.exp(s * t)
        q[j] = e * np.cos(w * t + 0.3)
        qd_carrier[j] = -w * e * np.sin(w * t + 0.3)
        qd_true[j] = s * q[j] + qd_carrier[j]
    u, v = m.u.T @ q, m.v.T @ q
    back = modal_coordinates(m, u, v)
    for j in (jb, j1):
        assert np.max(np.abs(back[j] - q[j])) < 1e-9 * np.max(np.abs(q[j]))
    others = [i for i in range(len(m.omega)) if i not in (jb, j1)]
    assert np.max(np.abs(back[others])) < 1e-9 * np.max(np.abs(q))
    qd = modal_coordinates(m, m.u.T @ qd_carrier, m.v.T @ qd_carrier)
    g = pair_growth(m, t, back, qd, (1.0, 5.0), Omega=1.0, filter=False)
    assert g[0].rate_per_s == pytest.approx(-0.3, abs=1e-6)
    assert g[1].rate_per_s == pytest.approx(1.2, abs=1e-6)
    assert g[1].r2 > 0.999999 and g[1].rate_per_rev == pytest.approx(1.2 * 2 * math.pi, abs=1e-5)
    assert g[2].roundoff and not g[0].roundoff and not g[1].roundoff
    qd = modal_coordinates(m, m.u.T @ qd_true, m.v.T @ qd_true)
    g = pair_growth(m, t, back, qd, (1.0, 5.0), filter=True)
    assert g[0].band is not None and g[1].band is not None
    assert g[0].rate_per_s == pytest.approx(-0.3, abs=1e-3)
    assert g[1].rate_per_s == pytest.approx(1.2, abs=1e-3)


def test_load_type_comes_from_the_case(straight):
    assert make_model("exudyn-beam", straight, elements=8).describe()["load_applied"] == \
        "follower"
    m = make_model("exudyn-rigid", straight.with_idealization(load="axial"))
    assert m.describe()["load_applied"] == "axial"
    semi = make_model("exudyn-beam", straight.with_idealization(load="semitangential"),
                      elements=8)
    assert semi.describe()["load_applied"] == "semitangential force law"
    with pytest.raises(InputError, match="idealization.load must be one of"):
        straight.with_idealization(load="radial")
    with pytest.raises(InputError, match="record_nodes applies to exudyn-beam only"):
        simulate(m, 0.02, 0.0, 1, record_nodes=True)


def test_axial_and_follower_torque_differ_only_under_torque(straight, modes8):
    """8 elements, nu = 0.02, 1e-3 rad tilt and the first bending pair kicked to 1e-6 m, 3
    revolutions (torque ramp over 2): identical without torque (bit for bit), different
    under Gamma = 0.0008. The recorded nodes match the bearing-end sensor, and the growth of
    the run is finite per pair."""
    kick = modes8.kick({("pair", 1): 1e-6})
    runs = {}
    for load_type in ("follower", "axial"):
        m = make_model("exudyn-beam", straight.with_idealization(load=load_type), elements=8)
        for gamma in (0.0, 0.0008):
            runs[load_type, gamma] = simulate(m, 0.02, gamma, 3, initial=(1e-3, 0.0),
                                              record_nodes=True, initial_velocity=kick)
    for k in ("U@1", "V@1", "U@0.5", "V@0.5"):
        assert np.array_equal(runs["follower", 0.0].outputs[k], runs["axial", 0.0].outputs[k])
    f, a = runs["follower", 0.0008].outputs, runs["axial", 0.0008].outputs
    dev = max(np.max(np.abs(f[k] - a[k])) / np.max(np.abs(f[k])) for k in ("U@0.5", "V@0.5"))
    assert dev > 1e-3, dev
    r = runs["follower", 0.0008]
    n = r.outputs["nodes_u"]
    assert n.shape == (9, r.tau.size)
    assert np.array_equal(n[-1], r.outputs["U@1"]) and np.array_equal(r.outputs["nodes_v"][4],
                                                                        r.outputs["V@0.5"])
    g = run_growth(modes8, r, window=(1.0, r.tau[-1] / (0.02 * straight.omega0)))
    assert all(np.isfinite(p.rate_per_s) for p in g.values())
    assert not g[1].roundoff


def test_period_map_recovers_known_multipliers(straight, modes8):
    """Node histories made from the two bearing shapes, x growing at +0.5 /s and y decaying at
    -0.2 /s, each at its own frequency: the one-period map fitted on the filtered modal
    coordinates has the multipliers exp(sigma pi / Omega) (moduli to 1e-4 relative)."""
    from types import SimpleNamespace

    from multibody.modal import pair_period_map

    m = modes8
    model = make_model("exudyn-beam", straight, elements=8, ramp_revolutions=0.0)
    nu = 0.0667
    Omega = nu * straight.omega0
    sig = {}
    for j in m.pair(0):
        sig[j] = 0.5 if m.kind[j] == "x-plane" else -0.2
    t = np.arange(0.0, 12.0, 2e-4)
    u = np.zeros((m.u.shape[1], t.size))
    v, du, dv = np.zeros_like(u), np.zeros_like(u), np.zeros_like(u)
    for j, s in sig.items():
        w = m.omega[j]
        q = 1e-6 * np.exp(s * t) * np.cos(w * t + 0.3)
        qd = 1e-6 * np.exp(s * t) * (s * np.cos(w * t + 0.3) - w * np.sin(w * t + 0.3))
        u += np.outer(m.u[j], q)
        v += np.outer(m.v[j], q)
        du += np.outer(m.u[j], qd)
        dv += np.outer(m.v[j], qd)
    result = SimpleNamespace(nu=nu, tau=Omega * t, outputs={"nodes_u": u, "nodes_v": v,
                                                              "nodes_du": du, "nodes_dv": dv})
    r = pair_period_map(m, result, model, order=0, settle=0.5)
    T = math.pi / Omega
    want = sorted([math.exp(0.5 * T)] * 2 + [math.exp(-0.2 * T)] * 2, reverse=True)
    assert np.sort(np.abs(r["multipliers"]))[::-1] == pytest.approx(want, rel=1e-4)
    assert r["rate_per_s"] == pytest.approx(0.5, rel=1e-3)
