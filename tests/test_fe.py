"""Finite-element shaft (reduced_models.fe): classical closed forms, rigid limit, convergence.

Every expected value is a closed form derived here (or an independent computation of the
same equations by another method), never a number taken from the code under test.
"""

import math

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.linalg import eigh, eigvals
from scipy.optimize import brentq
from scipy.sparse.linalg import eigs

from reduced_models.fe import FiniteElementShaft
from reduced_models.frequencies import natural_frequencies
from reduced_models.rigid import RigidLinear
from reduced_models.stability import floquet
from ujoint.errors import InputError


# ---- helpers ------------------------------------------------------------------------
def eq34_roots(kappa, count):
    """Lowest roots H of eq 34, H^3 (tan H - tanh H) = 2 kappa tan H tanh H (pinned at
    z = 0, spring K at z = l, kappa = K l^3 / EI), by bracketing + brentq. Written as
    H^3 (sin H cosh H - cos H sinh H) - 2 kappa sin H sinh H = 0 (times cos H cosh H), so
    it has no poles; H = 0 is excluded."""
    def f(H):
        return H**3 * (np.sin(H) * np.cosh(H) - np.cos(H) * np.sinh(H)) \
            - 2 * kappa * np.sin(H) * np.sinh(H)
    H = np.linspace(1e-3, (count + 1.5) * np.pi, 40001)
    v = f(H)
    roots = [brentq(f, a, b, xtol=1e-15, rtol=1e-15)
             for a, b, fa, fb in zip(H[:-1], H[1:], v[:-1], v[1:]) if fa * fb < 0]
    return np.array(roots[:count])


def first_order(M, C, K):
    n = M.shape[0]
    return np.block([[np.zeros((n, n)), np.eye(n)],
                     [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])


def hill_exponents(model, nu, gamma, sigma, harmonics=6, k=6):
    """Floquet exponents (per unit tau) near ``sigma`` by Hill's method, for a model whose
    coefficients have p1 = p2 = 1 (straight joint): x = e^(lam tau) sum_j c_j e^(2 i j tau),
    A(tau) = A0 + sin 2tau As + cos 2tau Ac. Independent of the Floquet engine and usable
    on the full nodal model, whose monodromy the engine cannot afford at low speed."""
    pc = model.coefficients(nu, gamma)
    n = pc.n_dof
    Minv = np.linalg.inv(pc.M)
    Z, I = np.zeros((n, n)), np.eye(n)
    A0 = np.block([[Z, I], [-Minv @ (pc.K0 + pc.Kp + pc.Kr), -Minv @ (pc.C0 + pc.Cp)]])
    As = np.block([[Z, Z], [-Minv @ pc.Ks, Z]])
    Ac = np.block([[Z, Z], [-Minv @ pc.Kc, Z]])
    j = np.arange(-harmonics, harmonics + 1)
    m = len(j)
    H = (sp.kron(sp.eye(m), sp.csr_matrix(A0)) - sp.kron(sp.diags(2j * j), sp.eye(2 * n))
         + sp.kron(sp.eye(m, k=-1), sp.csr_matrix(As / 2j + Ac / 2))
         + sp.kron(sp.eye(m, k=1), sp.csr_matrix(-As / 2j + Ac / 2)))
    return eigs(H.tocsc(), k=k, sigma=sigma, return_eigenvectors=False)


def pair_growth(model, nu, gamma, omega0, pair=(2, 3), **engine):
    """Largest Floquet growth (1/s) among multipliers whose eigenvector is dominated (in
    energy) by the at-rest modes ``pair`` of a modal model."""
    r = floquet(model, nu, gamma, keep_matrices=True, **engine)
    w, V = np.linalg.eig(r.monodromy[0])
    n = model.n_dof
    nu_n, B = model.modes_at_rest()
    q, qd = np.linalg.solve(B, V[:n]), np.linalg.solve(B, V[n:])
    energy = nu_n[:, None] ** 2 * np.abs(q) ** 2 + nu**2 * np.abs(qd) ** 2
    sel = np.isin(np.argmax(energy, axis=0), pair)
    return float(np.max(np.log(np.abs(w[sel])) / r.period * nu * omega0))


def divergence_torque(model, case, lo, hi):
    """Torque (N m) at which the lowest static eigenvalue of K(T) x = lam M x crosses 0
    (no spin): the smallest-modulus eigenvalue is real near divergence."""
    def lowest(T):
        M, _, K = model.constant_physical(0.0, case.gamma_from_torque(T))
        lam = eigvals(K, M)
        return lam[np.argmin(np.abs(lam))].real
    return brentq(lowest, lo, hi, xtol=1e-12 * hi)


@pytest.fixture(scope="module")
def iso(lab):
    """Isotropic, undamped laboratory shaft, straight joint."""
    return lab.replace(ky=lab.kx, cx=0.0, cy=0.0, alpha0=0.0, delta0=0.0)


# ---- 1. Euler-Bernoulli frequencies against eq 34 ------------------------------------
def test_bending_frequencies_converge_to_eq34_at_fourth_order(lab):
    exact = np.sort(np.concatenate([(eq34_roots(k, 4) / np.pi) ** 2
                                    for k in (lab.kx_beam, lab.ky_beam)]))
    err = {}
    for ne in (8, 16, 32):
        m = FiniteElementShaft(lab, elements=ne, modes="all", beam_theory="euler-bernoulli")
        nu_n = natural_frequencies(m, 0.0).nu_n[:8]
        err[ne] = np.abs(nu_n - exact) / exact
    # the two rigid-like modes are nearly exact at every mesh; the bending modes converge
    bend = slice(2, 8)
    assert np.all(err[32][bend] < 1e-5)
    ratio = err[8][2:6] / err[16][2:6]
    assert np.all((ratio > 12) & (ratio < 20)), ratio  # h^4: 16
    assert np.all(err[16][bend] < err[8][bend]) and np.all(err[32][bend] < err[16][bend])


def test_stiff_shaft_rigid_modes_are_rod_on_spring(lab):
    # rigid rod pinned at z = 0, spring K at z = l: (rho A l^3 / 3) th'' = -K l^2 th, so
    # omega^2 = 3 K / (rho A l) and omega / Omega0 = sqrt(3 K l^3 / EI) / pi^2
    stiff = lab.replace(youngs_modulus=lab.youngs_modulus * 1e4)
    m = FiniteElementShaft(stiff, elements=8, beam_theory="euler-bernoulli")
    nu_n = natural_frequencies(m, 0.0).nu_n[:2]
    rod = np.sqrt(3.0 * np.array([stiff.ky_beam, stiff.kx_beam])) / np.pi**2
    assert np.allclose(nu_n, rod, rtol=2e-5, atol=0)
    soft = natural_frequencies(FiniteElementShaft(lab, elements=8, beam_theory="euler-bernoulli"),
                               0.0).nu_n[:2]
    rod_soft = np.sqrt(3.0 * np.array([lab.ky_beam, lab.kx_beam])) / np.pi**2
    assert np.all(np.abs(nu_n / rod - 1) < np.abs(soft / rod_soft - 1) / 50)


# ---- 2. Greenhill -----------------------------------------------------------------------
@pytest.mark.parametrize("ne", [16, 32])
def test_greenhill_pinned_pinned_axial_torque(iso, ne):
    # EI w'''' + i T w''' = 0, w = 0 and EI w'' + i T w' = 0 at both ends (w = u + i v):
    # g = w'' + i k w' is linear and vanishes at both ends, so w' = b e^{-ikz} and w(l) = 0
    # needs e^{-ikl} = 1: T = 2 pi EI / l
    m = FiniteElementShaft(iso.replace(load="axial"), elements=ne, modes="all", root="pinned",
                           root_torque="axial", end="pinned")
    T_exact = 2 * np.pi * iso.bending_stiffness / iso.length
    T = divergence_torque(m, iso, 0.9 * T_exact, 1.1 * T_exact)
    assert abs(T / T_exact - 1) < 1e-3
    # below it the lowest frequency is real and positive, above it the shaft diverges
    for f, sign in ((0.98, 1), (1.02, -1)):
        M, _, K = m.constant_physical(0.0, iso.gamma_from_torque(f * T_exact))
        lam = eigvals(K, M)
        low = lam[np.argmin(np.abs(lam))]
        assert abs(low.imag) < 1e-9 * abs(low) and np.sign(low.real) == sign


# ---- 3. Nikolai: clamped-free shaft under end torques --------------------------------
@pytest.mark.parametrize("load", ["follower", "axial"])
def test_cantilever_flutters_under_any_follower_or_axial_torque(iso, load):
    m = FiniteElementShaft(iso.replace(load=load), elements=16, modes="all", root="clamped",
                           end="free")
    T = 0.05 * np.pi * iso.bending_stiffness / iso.length
    s = np.linalg.eigvals(first_order(*m.constant_physical(0.0, iso.gamma_from_torque(T))))
    assert np.max(s.real / np.abs(s)) > 1e-3


def test_cantilever_semitangential_is_conservative_and_diverges_at_pi(iso):
    # EI w''' + i T w'' = 0 at the free end integrates the field equation to
    # w'' + i k w' = c, w(0) = w'(0) = 0, so w' = c (1 - e^{-ikz}) / (ik); the
    # semitangential end moment gives w'' + (i k / 2) w' = 0 at l, i.e.
    # c (1 + e^{-ikl}) / 2 = 0: T = pi EI / l (k = T / EI)
    m = FiniteElementShaft(iso.replace(load="semitangential"), elements=16, modes="all",
                           root="clamped", end="free")
    T_cr = np.pi * iso.bending_stiffness / iso.length
    for f in (0.05, 0.5, 0.9, 0.99):
        M, C, K = m.constant_physical(0.0, iso.gamma_from_torque(f * T_cr))
        assert np.max(np.abs(K - K.T)) < 1e-12 * np.max(np.abs(K))  # conservative
        s = np.linalg.eigvals(first_order(M, C, K))
        assert np.all(np.abs(s.real) < 1e-9 * np.abs(s))
    T = divergence_torque(m, iso, 0.9 * T_cr, 1.1 * T_cr)
    assert abs(T / T_cr - 1) < 1e-4
    M, _, K = m.constant_physical(0.0, iso.gamma_from_torque(1.01 * T_cr))
    assert eigh(K, M, eigvals_only=True)[0] < 0


# ---- 4. rigid limit (eq 21) ------------------------------------------------------------
def test_stiff_shaft_frequencies_are_eq21(lab):
    stiff = lab.replace(youngs_modulus=lab.youngs_modulus * 1e4)
    nu_n = natural_frequencies(FiniteElementShaft(stiff, elements=8), 0.0).nu_n[:2]
    assert np.allclose(nu_n, [math.sqrt(stiff.Ky_t), math.sqrt(stiff.Kx_t)], rtol=3e-5, atol=0)


def test_rigid_limit_floquet_zone_I_matches_eq21(lab):
    """Physical kx, cx, T0, Omega stay fixed while E grows, so the rigid problem is the same
    one: nu -> nu Omega0 / Omega0(E), Gamma -> Gamma (Omega0 / Omega0(E))^2 (tau and the
    period pi are unchanged). Checks the joint-moment and follower-load signs against eq 21;
    an axial load torque does not reduce to eq 21."""
    G = 0.0008
    nus = np.linspace(0.06, 0.075, 31)
    rho = floquet(RigidLinear(lab), nus, G).spectral_radius
    nu_I = nus[np.argmax(rho)]
    rho_rigid = rho.max()
    assert rho_rigid > 1.05  # inside zone I

    def fe_rho(scale, load="follower"):
        stiff = lab.replace(youngs_modulus=lab.youngs_modulus * scale)
        r = stiff.omega0 / lab.omega0
        m = FiniteElementShaft(stiff.replace(load=load), elements=8, modes=4)
        return floquet(m, nu_I / r, G / r**2, liouville_tol=1e-6).spectral_radius[0]

    d2, d4 = abs(fe_rho(1e2) - rho_rigid), abs(fe_rho(1e4) - rho_rigid)
    assert d4 < d2 and d4 < 2e-5
    assert abs(fe_rho(1e4, "axial") - rho_rigid) > 1e-3


# ---- 5. Jeffcott rotor with material damping -------------------------------------------
def test_internal_damping_destabilizes_above_first_critical(lab):
    K = 1e3 * lab.bending_stiffness / lab.length**3  # stiff isotropic springs: the lowest
    case = lab.replace(kx=K, ky=K, cx=0.0, cy=0.0, alpha0=0.0, delta0=0.0,  # mode is bending
                       material_damping_ratio=0.01)
    m = FiniteElementShaft(case, elements=16, modes=8)
    nu_1 = m.modes_at_rest()[0][0]
    assert abs(nu_1 - (eq34_roots(1e3, 1)[0] / np.pi) ** 2) < 1e-3  # eq 34 (+ rotary inertia)
    for f, stable in ((0.5, True), (0.95, True), (1.05, False), (1.5, False)):
        rho = floquet(m, f * nu_1, 0.0).spectral_radius[0]
        assert (rho < 1.0) == stable, (f, rho)
    # at rest, a pinned-pinned Kelvin-Voigt shaft has zeta_n = mu omega_n / 2, which is the
    # case's material_damping_ratio for the first mode (mu = 2 zeta / Omega0, omega_1 = Omega0)
    pp = FiniteElementShaft(case, elements=16, modes=8, root="pinned", end="pinned",
                            beam_theory="euler-bernoulli")  # modes: no overdamped FE modes
    with np.errstate(invalid="ignore"):  # whirl sense of a pinned end: 0 / 0
        fr = natural_frequencies(pp, 0.0)
    zeta = fr.damping_ratio[:4]
    omega_n = fr.nu_n[:4] / np.sqrt(1 - zeta**2)  # |s|: undamped frequency
    assert np.allclose(zeta, 0.01 * omega_n, rtol=1e-9)
    assert abs(omega_n[0] - 1.0) < 5e-6  # 16 elements: ~1e-6


def test_internal_damping_on_soft_springs_destabilizes_the_rigid_like_modes(lab):
    # rigid-like modes carry a little curvature on a flexible shaft: above their own
    # critical speed internal damping makes them grow (very slowly)
    case = lab.replace(ky=lab.kx, cx=0.0, cy=0.0, alpha0=0.0, delta0=0.0,
                       material_damping_ratio=0.01)
    m = FiniteElementShaft(case, elements=8, modes=4)
    nu_r = m.modes_at_rest()[0][0]
    assert floquet(m, 0.5 * nu_r, 0.0).spectral_radius[0] < 1.0
    assert floquet(m, 2.0 * nu_r, 0.0).spectral_radius[0] > 1.0


# ---- 6. convergence of the first bending pair's Floquet growth ---------------------------
def test_first_bending_pair_growth_converges(lab):
    case = lab.replace(alpha0=0.0, delta0=0.0)
    nu, G = 0.02, 0.0008
    g = {ne: pair_growth(FiniteElementShaft(case, elements=ne, modes=8), nu, G, case.omega0,
                         liouville_tol=1e-6)  # rho ~ 2.2 over ~5000 steps: det S to ~1e-8
         for ne in (8, 16, 32)}
    d1, d2 = abs(g[16] - g[8]), abs(g[32] - g[16])
    assert d2 < d1 / 4 and d2 < 1e-4 * abs(g[32])
    # the follower load makes the first bending pair flutter (growth > 0)
    assert g[32] > 0
    # Hill's method on the same modal model reproduces the Floquet engine ...
    m8 = FiniteElementShaft(case, elements=16, modes=8)
    nu_b = m8.modes_at_rest()[0][2]
    lam = hill_exponents(m8, nu, G, 1j * nu_b / nu)
    assert abs(lam.real.max() * nu * case.omega0 / g[16] - 1) < 1e-6
    # ... and on the full nodal model, which modes=8 matches to 1e-3
    full = FiniteElementShaft(case, elements=16, modes="all")
    lam_full = hill_exponents(full, nu, G, 1j * nu_b / nu)
    assert abs(g[16] / (lam_full.real.max() * nu * case.omega0) - 1) < 1e-3


# ---- the joint moment and the interface ------------------------------------------------
def test_hooke_joint_averages_to_a_semitangential_root_torque(lab):
    # averaged over a revolution, the joint moment is T0 (K + t(0)) / 2 (bisector of the
    # driving axis K = (-a0, d0, 1) in xyz and the end tangent): its slope part is the
    # semitangential torque, its constant part T0 (-a0/2, d0/2) in the fixed frame
    hooke = FiniteElementShaft(lab, elements=4, modes="all").coefficients(1.0, 0.001)
    semi = FiniteElementShaft(lab, elements=4, modes="all", root="pinned",
                              root_torque="semitangential").coefficients(1.0, 0.001)
    assert np.allclose(hooke.K0 + hooke.Kp, semi.K0 + semi.Kp, rtol=0, atol=1e-15)
    T0 = lab.torque(0.001) / (lab.mass_per_length * lab.omega0**2 * lab.length**3)
    Px, Py = -T0 * lab.alpha0 / 2, T0 * lab.delta0 / 2
    # weak-form end term -du' P_y + dv' P_x: the forcing is +P_y on u'(0), -P_x on v'(0)
    f = np.zeros(hooke.n_dof)
    f[[0, 1]] = Py, -Px  # the first free dofs are u'(0), v'(0)
    assert np.allclose(hooke.f0, f, rtol=1e-14, atol=0)


def test_scaling_and_interface(lab):
    m = FiniteElementShaft(lab, elements=6, modes="all")
    a, b = m.coefficients(1.0, 0.0007), m.coefficients(0.3, 0.0007)
    assert np.allclose(b.M, 0.09 * a.M) and np.allclose(b.C0, 0.3 * a.C0)
    assert np.allclose(b.Cp, 0.09 * a.Cp) and np.allclose(b.K0, a.K0)
    c2 = m.coefficients(1.0, 0.0014)
    z = m.coefficients(1.0, 0.0)
    for name in ("K0", "Kp", "Ks", "Kc"):
        assert np.allclose(getattr(c2, name) - getattr(z, name),
                           2 * (getattr(a, name) - getattr(z, name)))
    assert m.n_dof == 4 * 7 - 2 == len(m.dof_names)
    # a rigid rotation u = beta z, v = -gamma z observed back
    beta, gamma = 0.01, -0.02
    q = np.zeros(m.n_dof)
    for i, name in enumerate(m.dof_names):
        kind, z = name.split("@")
        q[i] = {"u/l": beta * float(z), "u'": beta, "v/l": -gamma * float(z), "v'": -gamma}[kind]
    out = m.observe(np.concatenate([q, q])[:, None], stations=(0.3, 1.0))
    assert np.isclose(out["beta"][0], beta) and np.isclose(out["gamma"][0], gamma)
    assert np.isclose(out["U@0.3"][0], 0.3 * lab.length * beta)
    assert np.isclose(out["V@1"][0], -lab.length * gamma)
    assert np.allclose(m.end_map() @ q, [beta, -gamma])
    red = FiniteElementShaft(lab, elements=6, modes=5)
    shapes, nu_n = m.modal_basis(5)
    assert np.allclose(red.modes_at_rest()[0], nu_n)
    assert np.allclose(red.end_map(), m.end_map() @ shapes)


@pytest.mark.parametrize("kw, word", [
    ({"elements": 0}, "elements"), ({"modes": 0}, "modes"), ({"modes": 10**6}, "modes"),
    ({"beam_theory": "timoshenko"}, "beam_theory"),
    ({"root": "free"}, "root"), ({"root_torque": "x"}, "root_torque"),
    ({"end": "clamped"}, "end"), ({"speed_ratio": "bad"}, "speed_ratio"),
])
def test_bad_arguments_name_themselves(lab, kw, word):
    with pytest.raises(InputError, match=word):
        FiniteElementShaft(lab, **kw)


def test_default_keeps_the_converged_modes_only(lab):
    # each kept mode moves by under 0.1 % when the mesh is doubled, and the first one left out
    # moves by more: the default excludes the mesh's own modes
    m = FiniteElementShaft(lab, elements=16)
    n = m.modes
    coarse = FiniteElementShaft(lab, elements=16, modes="all").modal_basis(n + 2)[1]
    fine = FiniteElementShaft(lab, elements=32, modes="all").modal_basis(n + 2)[1]
    change = np.abs(coarse / fine - 1)
    assert 2 <= n < 4 * 17 - 4 and n % 2 == 0
    assert np.all(change[:n] < 1e-3) and np.any(change[n:n + 2] >= 1e-3)
    assert m.n_base == n and m.mode_choice == "converged"
    with pytest.raises(InputError, match="modes must be 'converged', 'all' or an integer"):
        FiniteElementShaft(lab, elements=16, modes="some")
