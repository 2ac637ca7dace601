"""The span torque's sign, the load-torque types and material damping (docs/torque.md).

References: the strong/weak identity of the Galerkin projection (integration by parts, with
the end conditions of eq 25), the one-function circulatory coupling written from the mode
slopes of eq 32 evaluated by mpmath, the section 5 closed-form root with the load's share of
the circulatory term, Ziegler's conservative semitangential torque, the stiff-shaft limit in
which the flexible model must become the rigid one for every load type, and the Jeffcott
rotor with rotating (material) damping.
"""

import math

import mpmath as mp
import numpy as np
import pytest

from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.flutter import flutter_eigenvalues, growth_margin
from reduced_models.frequencies import natural_frequencies
from reduced_models.multipliers import multipliers
from reduced_models.stability import floquet
from ujoint.errors import InputError


def _straight(case):
    return case.replace(alpha0=0.0, delta0=0.0)


def test_consistent_follower_is_eq31_with_reversed_beta(lab):
    """Weak form (span int Phi'' Psi', joint T0 t(0), follower end) == -(strong form of
    eq 31): the identity of docs/torque.md, to quadrature accuracy."""
    for n in (1, 3, 6):
        cons = FlexibleLinear(lab, n, rotary="paper").coefficients(1.0, 1.0)
        paper = FlexibleLinear(lab.with_idealization(torque_form="paper", load="follower"), n).coefficients(1.0, 1.0)
        assert np.max(np.abs(cons.Kp + paper.Kp)) < 1e-10 * np.max(np.abs(paper.Kp))
        for name in ("M", "C0", "Cp", "K0", "Ks", "Kc", "f0", "fs", "fc"):
            assert np.array_equal(getattr(cons, name), getattr(paper, name)), name


def _mp_slope(H, Z):
    """Phi'(Z) of eq 32 normalized to Phi(1) = 1, by mpmath."""
    H = mp.mpf(H)
    r = mp.sinh(H) / mp.sin(H)
    return H * (mp.cosh(H * Z) + r * mp.cos(H * Z)) / (mp.sinh(H) + r * mp.sin(H))


@pytest.mark.parametrize("form", ["consistent", "paper"])
def test_one_function_circulatory_coupling(lab, form):
    """Isotropic springs, one bending function per plane (function j): the skew part of the
    mean torque stiffness is (Gamma1 / 2) phi'(1)^2 (consistent) or
    (Gamma1 / 2) (2 phi'(0)^2 - phi'(1)^2) (as printed)."""
    case = _straight(lab.replace(ky=lab.kx))
    n = 3
    model = FlexibleLinear(case.with_idealization(torque_form=form), n)
    M, C, K = model.coefficients(1.0, 1.0).constant()
    K0 = model.coefficients(1.0, 0.0).constant()[2]
    T = (K - K0)  # per unit Gamma
    g1 = case.gamma1(1.0)
    for j in range(n):
        H = model.coef.Hx[j]
        d0, d1 = float(_mp_slope(H, 0)), float(_mp_slope(H, 1))
        skew = 0.5 * (T[j, n + j] - T[n + j, j])
        want = 0.5 * g1 * (d1**2 if form == "consistent" else 2 * d0**2 - d1**2)
        assert skew == pytest.approx(want, rel=1e-9)
    # the laboratory's first bending function: printed coupling -5.6 % of the consistent one
    H = model.coef.Hx[1]
    d0, d1 = float(_mp_slope(H, 0)), float(_mp_slope(H, 1))
    assert (2 * d0**2 - d1**2) / d1**2 == pytest.approx(-0.056, abs=0.002)


def test_bending_pair_growth_both_forms(lab):
    """The bending pair at nu = 0.003, Gamma = 0.0008, straight joint: about 1.19 /s with the
    consistent sign (the Exudyn beam: 1.18-1.22 /s, docs/multibody.md), 0.0069 /s as
    printed (today's reduced model). The paper form must reproduce the old numbers."""
    case = _straight(lab)
    cons = multipliers(FlexibleLinear(case, 3), 0.003, 0.0008, liouville_tol=None)
    paper = multipliers(FlexibleLinear(case.with_idealization(torque_form="paper", load="follower"), 3), 0.003, 0.0008,
                        liouville_tol=None)
    # at-rest modes 0.0665, 0.1195 (bearing), 1.5640, 1.5683 (first bending pair), ...
    g_cons, g_paper = cons.of_pair(1), paper.of_pair(1)  # modes 2 and 3
    assert g_cons == pytest.approx(1.188, rel=0.01)
    assert g_paper == pytest.approx(0.0069, rel=0.02)  # the paper's sign: 0.007
    undamped = _straight(lab.replace(cx=0.0, cy=0.0))
    p0 = multipliers(FlexibleLinear(undamped.with_idealization(torque_form="paper", load="follower"), 3), 0.02, 0.0008)
    assert p0.of_pair(1) == pytest.approx(0.006, rel=0.15)  # README value


@pytest.mark.parametrize("load,share", [("follower", 1.0), ("semitangential", 0.5), ("axial", 0.0)])
@pytest.mark.parametrize("damping", [0.0, 1.0])
def test_rigid_load_types_closed_form(lab, load, share, damping):
    """Section 5's root with Gamma -> (2 f - 1) Gamma (docs/torque.md, rigid limit)."""
    c = lab.replace(kx=lab.ky, cx=damping * lab.cy, cy=damping * lab.cy)
    nu, gamma = 0.5, 1e-3
    lam = flutter_eigenvalues(RigidLinear(c.replace(load=load)), nu, gamma)
    K, C, eta, G = c.Ky_t, c.Cy_t, c.eta, (2 * share - 1) * gamma
    ref = (-C + eta * nu * 1j + np.sqrt((C**2 - nu**2 * eta**2 - 4 * K)
                                        + (4 * G - 2 * C * nu * eta) * 1j)) / (2 * nu)
    assert np.min(np.abs(lam - ref)) < 1e-12 * abs(ref)


def test_semitangential_load_removes_rigid_flutter(lab):
    """The paper's 'unstable for every torque when undamped' (section 5) is the follower
    load's circulatory term; a conservative (semitangential) load has none: neutral."""
    c = lab.replace(cx=0.0, cy=0.0)
    for nu in (0.02, 0.5, 2.0):
        for gamma in (1e-4, 1e-3):
            assert growth_margin(RigidLinear(c.replace(load="follower")), nu, gamma) > 0
            assert growth_margin(RigidLinear(c.replace(load="axial")), nu, gamma) > 0
            lam = flutter_eigenvalues(RigidLinear(c.replace(load="semitangential")), nu, gamma)
            assert np.max(np.abs(lam.real)) < 1e-12 * np.max(np.abs(lam))


@pytest.mark.parametrize("load", ["follower", "semitangential", "axial"])
def test_stiff_flexible_shaft_tends_to_rigid_for_every_load(lab, load):
    """The Galerkin end terms of each load type against the rigid model's circulatory factor:
    E x s with Gamma / s and nu / sqrt(s) leaves the rigid problem unchanged; the flexible
    model's bearing-mode flutter rate (eq 36) must approach the rigid one (eq 35)."""
    def rates(s):
        case = lab.replace(youngs_modulus=s * lab.youngs_modulus, cx=0.0, cy=0.0)
        nu, g = 0.05 / math.sqrt(s), 0.0008 / s
        lr = flutter_eigenvalues(RigidLinear(case.replace(load=load)), nu, g)
        # the weak rotary form keeps the rigid-body gyroscopic term eta of eq 21, which the
        # undamped rigid flutter needs (flexible.py docstring)
        lf = flutter_eigenvalues(FlexibleLinear(case.replace(load=load), 1, rotary="consistent"), nu, g)
        lr, lf = lr[np.argsort(lr.imag)], lf[np.argsort(lf.imag)]
        return lr, np.max(np.abs(lf.real - lr.real)), np.max(np.abs(lf - lr))

    r1, dre1, d1 = rates(1.0)
    r100, dre100, d100 = rates(100.0)
    assert np.allclose(r1, r100, rtol=1e-6)  # the rigid problem is unchanged
    # eigenvalues converge like kappa = K l^3 / EI (a factor 100 here)
    assert d100 < 0.05 * d1
    assert dre100 < 0.05 * dre1 + 1e-3 * np.max(np.abs(r1.real)) + 1e-14


def test_paper_form_accepts_only_the_follower_load(lab):
    with pytest.raises(InputError, match="consistent"):
        FlexibleLinear(lab.replace(torque_form="paper", load="axial"), 2)
    with pytest.raises(InputError, match="idealization.load must be one of"):
        lab.with_idealization(load="sideways")
    with pytest.raises(InputError, match="idealization.torque_form must be one of"):
        lab.with_idealization(torque_form="printed")


def test_case_file_sets_torque_form_and_load(tmp_path):
    from importlib import resources

    from ujoint.cases import load_case
    from ujoint.errors import CaseError

    full = resources.files("ujoint.data").joinpath("lab.toml").read_text()
    p = tmp_path / "c.toml"
    # the legacy [torque] table sets what [idealization] leaves unstated
    text = full.replace('load = "follower"\n', "", 1)
    p.write_text(text + '\n[torque]\nform = "paper"\nload = "follower"\n')
    c = load_case(p)
    assert (c.torque_form, c.load) == ("paper", "follower")
    assert FlexibleLinear(c, 2).torque_form == "paper"
    # one source of truth: a field stated in both tables is refused
    p.write_text(full + '\n[torque]\nload = "follower"\n')
    with pytest.raises(CaseError, match=r"torque\.load.*also set by idealization\.load"):
        load_case(p)
    p.write_text(text + '\n[torque]\nload = "sideways"\n')
    with pytest.raises(CaseError, match=r"torque\.load"):
        load_case(p)
    p.write_text(text + '\n[torque]\nsign = 1\n')
    with pytest.raises(CaseError, match=r"torque\.sign.*unknown"):
        load_case(p)


# ---- material (Kelvin-Voigt) damping ------------------------------------------------------
def test_material_damping_ratio_at_rest(lab):
    """At rest a bending mode gets the damping ratio zeta_m nu_n (mu omega_n / 2 with
    mu Omega0 = 2 zeta_m), less its small share of spring energy."""
    zm = 0.005
    case = lab.replace(material_damping_ratio=zm, cx=0.0, cy=0.0)
    r = natural_frequencies(FlexibleLinear(case, 3), 0.0)
    for nu_n, zeta in zip(r.nu_n[2:4], r.damping_ratio[2:4]):
        assert zeta == pytest.approx(zm * nu_n, rel=0.01)


def test_jeffcott_rotating_damping(lab):
    """Isotropic springs, no dampers, no torque, material damping only: the forward whirl of
    the first bending pair decays below its critical speed and grows above it, at the
    Jeffcott rate zeta_m w_n^2 / Omega0 (Omega / w_n - 1) per unit Omega0 t."""
    zm = 0.002
    case = _straight(lab.replace(ky=lab.kx, cx=0.0, cy=0.0, material_damping_ratio=zm))
    model = FlexibleLinear(case, 2)
    wn = natural_frequencies(model, 0.0).nu_n[2]
    for ratio in (0.8, 1.2):
        nu = ratio * wn
        lam = flutter_eigenvalues(model, nu, 0.0) * nu  # per unit Omega0 t
        # the bending pair only: the bearing modes run far above their own critical speed
        # and are destabilized too (no bearing dampers), which is the same physics
        pair = lam[np.abs(np.abs(lam.imag) - wn) < 0.2 * wn]
        grow = np.max(pair.real)
        want = zm * wn**2 * (ratio - 1.0)
        assert grow == pytest.approx(want, rel=0.05)
        assert (grow < 0) == (ratio < 1)
    # Floquet (exact periodic form, straight joint: constant coefficients) agrees
    r = floquet(model, 1.2 * wn, 0.0)
    assert r.spectral_radius[0] > 1.0


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
@pytest.mark.parametrize("load", ["follower", "axial", "semitangential"])
@pytest.mark.parametrize("zeta_m", [0.0, 0.005])
def test_galerkin_and_finite_elements_agree_pair_by_pair(case_name, load, zeta_m, request):
    """Two discretizations that share no equations (Galerkin eq 31 corrected, weak form with
    the eq 32 functions; Hermite finite elements reduced to 8 modes): the growth per second of
    the bearing pair and the first bending pair at nu = 0.02 (case joint) agree to 1 % of the
    larger rate, for every load type, with and without material damping."""
    from reduced_models import make_model

    case = request.getfixturevalue(case_name).replace(load=load, material_damping_ratio=zeta_m)
    gamma = 0.0008 if case_name == "lab" else 0.0002
    # with material damping the high modes decay by e^-60 and more per period, so det S is
    # round-off and the engine's relative Liouville check cannot be met
    tol = None if zeta_m else 1e-8
    rg = multipliers(FlexibleLinear(case, 4), 0.02, gamma, liouville_tol=tol)
    rf = multipliers(make_model("fe", case, elements=16, modes=8), 0.02, gamma, liouville_tol=tol)
    for pair in (0, 1):
        a, b = rg.of_pair(pair), rf.of_pair(pair)
        assert abs(a - b) <= 0.01 * max(abs(a), abs(b)), (pair, a, b)


def test_shaft_between_two_hooke_joints_is_conservative(lab):
    """Ziegler: a torque passed through Hooke joints at both ends (on average semitangential
    at each end) is conservative, so the mean torque stiffness is symmetric; a follower or
    axial load is not. Unlike Greenhill's or Nikolai's problems (invariant under T -> -T),
    this fails if the span term's sign is flipped against the end moments."""
    from reduced_models import make_model

    def torque_stiffness(model):
        K1 = model.coefficients(1.0, 1.0).constant()[2]
        K0 = model.coefficients(1.0, 0.0).constant()[2]
        return K1 - K0

    for load, symmetric in (("semitangential", True), ("follower", False), ("axial", False)):
        case = lab.replace(load=load)
        for model in (FlexibleLinear(case, 4),
                      make_model("fe", case, elements=8, root="pinned",
                                 root_torque="semitangential", end="pinned"),
                      make_model("fe", case, elements=8)):  # Hooke root, bearing end
            T = torque_stiffness(model)
            asym = np.max(np.abs(T - T.T)) / np.max(np.abs(T))
            assert (asym < 1e-9) == symmetric, (load, model.name, asym)
