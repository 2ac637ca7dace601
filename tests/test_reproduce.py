"""comparisons/reproduce.py and comparisons/section6.py: the cheap parts of ``ujoint
reproduce`` (the CLI has no switch for parts: ``reproduce.run`` runs all of them, about four
minutes), called one by one and checked against references that share no code with them:

* closed forms: the rigid frequencies sqrt(K~); the roots of eq 34 (own root finder in
  tests/test_frequencies.py); the flutter boundary of eq 35 by the Routh-Hurwitz condition
  (a quadratic in Gamma, below); the static deflection of the mean of eq 21 (a 2 x 2 solve);
* the monodromy matrix of eq 21 transcribed from the paper (with the exact Hooke ratio in
  the gyroscopic term) and integrated here by scipy, for the zone edges and the monodromy
  flutter boundary of section 6;
* the paper's printed values (comparisons/paper.py), at the tolerances the README states.

Sweeps run in this process (workers=1, no cache); about 15 s in all.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from comparisons import paper, reproduce, section6
from reduced_models import RigidLinear
from tests.test_frequencies import eb_frequencies
from ujoint import config


@pytest.fixture(autouse=True)
def _in_process():
    with config.settings(workers=1, cache=False, progress=False):
        yield


def _paper_form(case):
    """As ``reproduce.run`` takes the case: eq 31 as printed, follower load."""
    return case.replace(torque_form="paper", load="follower")


# ---- independent references ----------------------------------------------------------------
def p2_hooke(tau, a0, d0):
    """Textbook Hooke-joint speed ratio for the driving arm turned by alpha0 about Y and
    delta0 about x: arm in the driven frame (cos a0 cos t, sin a0 sin d0 cos t + cos d0 sin t)."""
    a = math.cos(a0) * np.cos(tau)
    b = math.sin(a0) * math.sin(d0) * np.cos(tau) + math.cos(d0) * np.sin(tau)
    return math.cos(a0) * math.cos(d0) / (a * a + b * b)


def eq21_matrix(case, nu, gamma, tau):
    """First-order matrix of the homogeneous eq 21 as printed (C~y2, C~x2 are C~y, C~x)."""
    G = gamma
    gyro = case.eta * nu * p2_hooke(tau, case.alpha0, case.delta0)
    C = nu * np.array([[case.Cy_t, gyro], [-gyro, case.Cx_t]])
    K = (np.diag([case.Ky_t, case.Kx_t]) + G * np.array([[0.0, 1.0], [-1.0, 0.0]])
         + G * math.sin(2 * tau) * np.array([[-1.0, 0.0], [0.0, 1.0]])
         + G * math.cos(2 * tau) * np.array([[0.0, 1.0], [1.0, 0.0]]))
    A = np.zeros((4, 4))
    A[:2, 2:] = np.eye(2)
    A[2:, :2] = -K / nu**2
    A[2:, 2:] = -C / nu**2
    return A


def spectral_radius_eq21(case, nu, gamma):
    """Monodromy over the period pi of eq 21 (tau = Omega t), by scipy's DOP853."""
    sol = solve_ivp(lambda t, y: (eq21_matrix(case, nu, gamma, t) @ y.reshape(4, 4)).ravel(),
                    (0.0, math.pi), np.eye(4).ravel(), method="DOP853", rtol=1e-11, atol=1e-13)
    return float(np.max(np.abs(np.linalg.eigvals(sol.y[:, -1].reshape(4, 4)))))


def flutter_gamma_eq35(case, nu):
    """Eq 35's flutter onset by Routh-Hurwitz. Its characteristic polynomial is
    (nu^2 l^2 + nu Cy l + Ky)(nu^2 l^2 + nu Cx l + Kx) + (nu^2 eta l + Gamma)^2, a quartic
    a4..a0 in which Gamma enters a1 = p + q Gamma and a0 = r + Gamma^2 only; the Hurwitz
    determinant a3 a2 a1 - a4 a1^2 - a3^2 a0 then is a quadratic in Gamma, whose positive
    root is the onset."""
    Cx, Cy, Kx, Ky, eta = case.Cx_t, case.Cy_t, case.Kx_t, case.Ky_t, case.eta
    a4, a3 = nu**4, nu**3 * (Cx + Cy)
    a2 = nu**2 * (Kx + Ky) + nu**2 * Cx * Cy + nu**4 * eta**2
    p, q, r = nu * (Cy * Kx + Cx * Ky), 2 * nu**2 * eta, Kx * Ky
    coeffs = [-(a4 * q * q + a3 * a3), q * (a3 * a2 - 2 * a4 * p), a3 * a2 * p - a4 * p * p - a3 * a3 * r]
    return min(g.real for g in np.roots(coeffs) if abs(g.imag) < 1e-30 and g.real > 0)


# ---- part "frequencies" ------------------------------------------------------------------
def test_frequency_table_against_closed_forms_and_the_paper(lab, automotive):
    for case, tol_paper in ((lab, {0: 0.01, 1: 0.015, 2: 1e-3, 3: 1e-3}),
                            (automotive, {0: 3e-3, 1: 3e-3, 2: 5e-3, 3: 5e-3})):
        table = reproduce.frequency_table(_paper_form(case))
        # at nu = 0 the planes part: damped oscillators q'' + C~ q' + K~ q = 0 in Omega0 t
        rigid = sorted([math.sqrt(case.Ky_t - case.Cy_t**2 / 4), math.sqrt(case.Kx_t - case.Cx_t**2 / 4)])
        assert table["models"]["rigid"] == pytest.approx(rigid, rel=1e-10)
        assert set(table["models"]) == {"rigid"} | {f"flexible N={n}" for n in range(1, 7)}
        assert table["paper"] == list(paper.NATURAL_FREQUENCIES[paper.machine(case)])
        exact = np.sort(np.concatenate([eb_frequencies(case.kx_beam, 2),
                                        eb_frequencies(case.ky_beam, 2)]))
        flex = table["models"]["flexible N=6"]
        if case is lab:  # rotary inertia X3 = 7e-6: the roots of eq 34 (README: to 1e-4)
            assert flex == pytest.approx(exact, rel=1e-4)
            assert table["models"]["flexible N=1"] == pytest.approx(exact[:2], rel=1e-4)
        else:  # X3 = 7.6e-4 lowers the bending pair by 0.45 % (paper's rotary form)
            assert flex[:2] == pytest.approx(exact[:2], rel=1e-3)
            assert all(-0.006 < f / e - 1 < -0.003 for f, e in zip(flex[2:], exact[2:]))
        ours = table["models"]["rigid"] + [None, None]
        for j, ref in enumerate(table["paper"]):  # the README's "differences from the paper"
            value = flex[j] if j >= 2 or (case is lab and j == 1) else ours[j]
            assert value == pytest.approx(ref, rel=tol_paper[j]), (case.name, j, value, ref)
    # the four frequencies agree from N = 2 to N = 6 (README: better than 1e-6)
    rows = [table["models"][f"flexible N={n}"] for n in range(2, 7)]
    assert np.max(np.abs(np.array(rows) / rows[-1] - 1)) < 1e-6


def test_frequency_report_lines(lab):
    text = reproduce.render({"case": "laboratory",
                             "frequencies": reproduce.frequency_table(_paper_form(lab))})
    assert "| paper | 0.067 | 0.121 | 1.564 | 1.569 |" in text
    assert "| rigid | 0.06656 (-0.65 %) | 0.12003 (-0.80 %) |  |  |" in text
    assert "| flexible N=4 | 0.06647 (-0.79 %) | 0.11950 (-1.24 %) | 1.56402 (+0.00 %) | " \
           "1.56830 (-0.04 %) |" in text


# ---- part "flutter" ----------------------------------------------------------------------
def test_flutter_part_against_routh_hurwitz_and_the_paper(lab, tmp_path):
    case = _paper_form(lab)
    res = reproduce.flutter_part(case, tmp_path, 2.0)
    nus = np.linspace(0.02, 2.0, 100)
    onset = [flutter_gamma_eq35(case, nu) for nu in nus]
    assert res["rigid-linear"]["min_gamma_f_in_speed_range"] == pytest.approx(min(onset), rel=1e-8)
    assert nus[int(np.argmin(onset))] == 2.0 and min(onset) == pytest.approx(0.00448, abs=5e-6)
    # the paper: both boundaries lie outside the practical box, and without damping both
    # models flutter at every (nu, Gamma > 0) (Routh-Hurwitz: a3 = 0 leaves -a4 a1^2 < 0)
    for name in ("rigid-linear", "flexible"):
        assert res[name]["outside_box"] is True
        assert res[name]["min_gamma_f_in_speed_range"] > case.gamma_max
    assert res["zero_damping_all_unstable"] is True and res["zero_damping_min_margin"] > 0
    assert res["closed_form_error"] < 1e-12
    assert (tmp_path / res["figure"]).stat().st_size > 0
    text = reproduce.render({"case": "laboratory", "flutter": res})
    assert f"| rigid-linear | {min(onset):.5f} | True |" in text


@pytest.mark.parametrize("nu, gamma", [(0.05, 1e-4), (0.5, 1e-3), (2.0, 1e-3)])
def test_section5_closed_form_root_is_an_eigenvalue_of_eq35(lab, nu, gamma):
    """``closed_form_root`` (equal springs and dampers) against eq 35 transcribed here."""
    sym = lab.replace(kx=lab.ky, cx=lab.cy)
    K, C, eta = sym.Ky_t, sym.Cy_t, sym.eta
    A = np.zeros((4, 4))
    A[:2, 2:] = np.eye(2)
    A[2:, :2] = -np.array([[K, gamma], [-gamma, K]]) / nu**2
    A[2:, 2:] = -nu * np.array([[C, eta * nu], [-eta * nu, C]]) / nu**2
    lam = np.linalg.eigvals(A)
    root = reproduce.closed_form_root(sym, nu, gamma)
    assert np.min(np.abs(lam - root)) < 1e-12 * abs(root)


# ---- part "responses": the static deflection ----------------------------------------------
def test_static_midspan_is_the_mean_of_eq21(lab):
    """Mean of eq 21 over a period: [[Ky, G], [-G, Kx]] (gamma, beta) = G (-alpha0, delta0);
    mid-span of the turned shaft, axis (sin b cos g, -sin g, cos b cos g): U = (l/2) sin b cos g,
    V = -(l/2) sin g. Paper: 0.53 mm (README: rigid 0.532)."""
    case, g = _paper_form(lab), paper.FORCED["gamma"]
    st = reproduce.static_midspan(case, g)
    gm, bt = np.linalg.solve([[case.Ky_t, g], [-g, case.Kx_t]], [-g * case.alpha0, g * case.delta0])
    half = 0.5 * case.length * 1e3
    assert st["rigid"]["U"] == pytest.approx(half * math.sin(bt) * math.cos(gm), rel=1e-12)
    assert st["rigid"]["V"] == pytest.approx(-half * math.sin(gm), rel=1e-12)
    assert st["rigid"]["U"] == pytest.approx(paper.FORCED["midspan_static_mm"], rel=0.01)
    # bending adds a little to the rigid turn on the spring (README: 0.02 mm)
    assert 0 < st["flexible N=1"]["U"] - st["rigid"]["U"] < 0.03


# ---- section 6 -------------------------------------------------------------------------------
def _lab_section6(rigid=(), flutter_vs_monodromy=()):
    """The laboratory section-6 results with only the parts computed here (for render)."""
    return {"gamma_0.0008": {"paper_width_rpm": paper.LAB_WIDTHS_0_0008, "rigid": list(rigid),
                             "flexible N=2": [], "edge_difference_percent": {}},
            "flexible_zones": {}, "zeta_0.01": {}, "charts": {},
            "flutter_vs_monodromy": list(flutter_vs_monodromy)}


def test_section6_zones_edges_names_and_widths(lab):
    """Rigid laboratory zones at Gamma = 0.0008 (Fig 5): each named zone contains its
    resonance speed from sqrt(K~), its edges are where the spectral radius of eq 21
    (integrated here) crosses 1 (to 2e-7 in nu: the engine's xtol is 1e-7; measured
    <= 1.7e-8), and the widths are the paper's within what the README states (I -9 %,
    III +9 % within 10 %; IV +19 %, II -17 % within 20 %). In rho the edges of I are off by
    up to 8e-5, which says nothing: there rho - 1 grows like a square root."""
    case = _paper_form(lab)
    z = section6.zones(RigidLinear(case), 0.0008, 0.015, 0.15, n_scan=1351)
    named = {iv["paper_name"]: iv for iv in z.intervals if iv["paper_name"]}
    assert set(named) == {"I", "II", "III", "IV"}
    n1, n2 = math.sqrt(case.Ky_t), math.sqrt(case.Kx_t)
    centre = {"I": n1, "II": n2, "III": (n1 + n2) / 2, "IV": (n2 - n1) / 2}
    for name, iv in named.items():
        assert iv["nu_lo"] < centre[name] < iv["nu_hi"], (name, iv)
        assert iv["label"].startswith(f"{name}: ")
        width = case.rpm(iv["nu_hi"] - iv["nu_lo"])
        assert iv["width_rpm"] == pytest.approx(width, rel=1e-9)
        tol = 0.10 if name in ("I", "III") else 0.20
        assert width == pytest.approx(paper.LAB_WIDTHS_0_0008[name], rel=tol), name
        for edge in (iv["nu_lo"], iv["nu_hi"]):
            mine = brentq(lambda x: spectral_radius_eq21(case, x, 0.0008) - 1.0,
                          edge - 2e-5, edge + 2e-5, xtol=1e-11)
            assert abs(edge - mine) < 2e-7, (name, edge, mine)
    lines = section6.render(_lab_section6(rigid=section6._zone_rows(z)), "laboratory")
    iv = named["I"]
    assert (f"| {iv['label']} | principal | {iv['nu_lo']:.5f} | {iv['nu_hi']:.5f} | "
            f"{iv['width_rpm']:.1f} |") in lines
    assert "| (none) | | | | |" in lines  # the empty flexible table


def test_section6_flutter_vs_monodromy(lab):
    """Both columns from outside: eqs 35-37 by Routh-Hurwitz (1e-8) and the boundary
    rho = 1 of eq 21 integrated here (1e-6); the monodromy boundary is the lower one, by the
    README's -0.88 % and -0.15 % at nu = 1 and 2."""
    case = _paper_form(lab)
    rows = section6.flutter_vs_monodromy(RigidLinear(case), [1.0, 2.0])
    for row, printed in zip(rows, (-0.0088, -0.0015)):
        nu = row["nu"]
        assert row["gamma_f_section5"] == pytest.approx(flutter_gamma_eq35(case, nu), rel=1e-8)
        gm = row["gamma_f_monodromy"]
        assert spectral_radius_eq21(case, nu, gm * (1 - 1e-6)) < 1.0 < \
            spectral_radius_eq21(case, nu, gm * (1 + 1e-6))
        assert row["relative_difference"] == pytest.approx(printed, abs=5e-5)
    text = section6.render(_lab_section6(flutter_vs_monodromy=rows), "laboratory")
    r = rows[0]
    assert (f"| 1 | {r['gamma_f_section5']:.6f} | {r['gamma_f_monodromy']:.6f} | "
            f"{100 * r['relative_difference']:+.3f} % |") in text


def test_section6_only_for_the_papers_machines(lab, tmp_path):
    mine = lab.replace(reference=None)
    assert paper.machine(mine) is None
    assert section6.run(mine, tmp_path) is None
    assert list(tmp_path.iterdir()) == []
