"""The Campbell diagram: lines tracked by mode shape through a crossing and a veering, and the
Floquet zones where the lines cross the k x lines."""

import numpy as np
import pytest
from scipy.optimize import brentq

from reduced_models.campbell import campbell, campbell_diagram, mac, track
from reduced_models.frequencies import natural_frequencies
from reduced_models.rigid import RigidLinear
from ujoint.errors import InputError


class _Case:
    name = "two-mode toy"

    @staticmethod
    def rpm(nu):
        return 60.0 * nu


class NearCrossing:
    """Two modes, M = I, no damping: mode a at nu_n = 1 for every speed, mode b at
    nu_n = 0.5 + nu, coupled by ``eps`` (a veering of gap about eps at nu = 0.5)."""

    name = "toy"
    case = _Case()

    def __init__(self, eps):
        self.eps = eps

    def constant_physical(self, nu, gamma):
        K = np.array([[1.0, self.eps], [self.eps, (0.5 + nu) ** 2]])
        return np.eye(2), np.zeros((2, 2)), K

    def end_map(self):
        return np.eye(2)


def test_mac_of_a_shape_with_itself_and_with_an_orthogonal_one():
    a = np.array([[1.0, 0.0], [0.0, 1.0j]])
    assert np.allclose(mac(a, a), np.eye(2))
    assert np.allclose(mac(a, 3.0 * a), np.eye(2))


def test_a_line_keeps_its_mode_through_a_near_crossing():
    # a veering far narrower than the speed step: the shapes hardly mix at any speed of the
    # diagram, so each line keeps its mode: the lower line at the start (mode b) ends on top
    nus = np.linspace(0.0, 1.0, 20)  # no speed at the crossing itself (fully mixed there)
    res = campbell(NearCrossing(1e-5), nus)
    assert res.followed and res.mac_min.min() > 0.99
    assert res.nu_n[0, 0] == pytest.approx(0.5, abs=1e-6)
    assert res.nu_n[-1, 0] == pytest.approx(1.5, abs=1e-6)  # mode b, not re-sorted
    assert res.nu_n[-1, 1] == pytest.approx(1.0, abs=1e-6)
    # sorting by frequency would have swapped them: the tracked lines cross
    assert np.any(np.diff(np.sign(res.nu_n[:, 0] - res.nu_n[:, 1])) != 0)


def test_a_resolved_veering_is_followed_along_its_branches():
    # a veering wider than the speed step: the shapes turn over several speeds and each line
    # follows its branch (the lines do not cross), every step followed
    eps = 0.15
    res = campbell(NearCrossing(eps), np.linspace(0.0, 1.0, 31))
    assert res.followed
    assert np.all(res.nu_n[:, 0] < res.nu_n[:, 1])
    # the branches' closed form: eigenvalues of the 2 x 2 stiffness
    nu = res.nu
    k2 = (0.5 + nu) ** 2
    lo = np.sqrt(0.5 * (1 + k2) - np.sqrt(0.25 * (1 - k2) ** 2 + eps**2))
    assert np.allclose(res.nu_n[:, 0], lo, rtol=1e-9)


def test_track_matches_a_shuffled_copy():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(5, 5)) + 1j * rng.normal(size=(5, 5))
    perm = rng.permutation(5)
    orders, mac_min = track([a, a[:, perm]])
    assert np.array_equal(perm[orders[1]], np.arange(5)) and np.allclose(mac_min, 1.0)


def _closed_form_crossing(model, zone, gamma, centre):
    """The speed where the zone's emanation frequency at speed (eqs 39-40 with the
    at-speed frequencies of eqs 35-37) meets k nu, from natural_frequencies alone."""
    kind, modes, k = zone["kind"], zone["modes"], zone["order"]

    def f(nu):
        w = natural_frequencies(model, nu, gamma).nu_n
        if kind == "principal":
            e = w[modes[0] - 1]
        else:
            a, b = w[modes[0] - 1], w[modes[1] - 1]
            e = 0.5 * (a + b) if kind == "sum" else 0.5 * abs(b - a)
        return e - k * nu

    return brentq(f, 0.5 * centre, 1.5 * centre, xtol=1e-12)


def test_tongue_centres_lie_on_the_line_crossings(lab):
    # laboratory, rigid, at the paper's section-6 torque (the zones are apart there)
    gamma = 0.0008
    model = RigidLinear(lab)
    nus = np.linspace(0.01, 0.2, 381)
    res = campbell_diagram(model, nus, gamma, n_tongue=5)
    assert res.followed and len(res.zones) >= 4
    step = (0.2 - 0.01) / (max(2001, 4 * 381) - 1)  # the zones' scan step
    checked = 0
    for z, x in zip(res.zones, res.crossings):
        if z["kind"] == "flutter":
            continue
        centre = 0.5 * (z["nu_lo"] + z["nu_hi"])
        ref = _closed_form_crossing(model, z, gamma, centre)
        # the diagram draws the crossing where the frequencies put it (interpolated lines)
        assert x[0] == pytest.approx(ref, rel=2e-3), z["label"]
        assert x[1] == pytest.approx(z["order"] * x[0])
        # and the Floquet zone holds it, within the zone-width resolution
        assert abs(ref - centre) <= 0.5 * (z["nu_hi"] - z["nu_lo"]) + step, z["label"]
        checked += 1
    assert checked >= 4
    # the strip chart is the same model's: unstable at a zone's centre at the working torque
    assert res.tongue_unstable.shape == (5, len(nus))


def test_campbell_refuses_bad_speeds(lab):
    with pytest.raises(InputError, match="strictly increasing"):
        campbell(RigidLinear(lab), [0.1, 0.05])
    with pytest.raises(InputError, match="gamma"):
        campbell(RigidLinear(lab), [0.05, 0.1], gamma=-1.0)


def test_torsion_lines_are_labelled_and_lie_at_the_rod_frequencies(lab):
    # a prescribed load torque on an elastic shaft: the FE model carries the fixed-free
    # torsional rod at the root (reduced_models/root_spin.py); its lines are labelled
    # torsion and lie at (2j - 1) pi c / 2 l, c = sqrt(G / rho) (closed form; the coupling
    # to the lateral motion is of order eta tan^2 chi)
    from reduced_models.fe import FiniteElementShaft

    case = lab.with_idealization(load_law="constant", torsion="elastic")
    model = FiniteElementShaft(case, elements=8, modes=6)
    res = campbell(model, [0.05, 0.1, 0.2])
    tors = [j for j in range(res.nu_n.shape[1]) if res.line_whirl(j) == "torsion"]
    assert tors, "no torsion line"
    c = (case.shear_modulus / case.density) ** 0.5
    rod = [(2 * j - 1) * np.pi * c / (2 * case.length) / case.omega0 for j in (1, 2, 3, 4)]
    for j in tors:
        assert min(abs(res.nu_n[0, j] / r - 1) for r in rod) < 1e-2, res.nu_n[0, j]
    lateral = [j for j in range(res.nu_n.shape[1]) if j not in tors]
    assert all(res.line_whirl(j) in ("forward", "backward", "planar") for j in lateral)


def test_the_diagram_saves_and_loads_back(lab, tmp_path):
    from ujoint.results import load

    res = campbell_diagram(RigidLinear(lab), np.linspace(0.05, 0.08, 24), 0.0008, n_tongue=3,
                           n_scan=201)
    assert res.zones  # zone I lies in this window
    for suffix in (".json", ".npz"):
        back = load(res.save(tmp_path / f"c{suffix}"))
        assert np.array_equal(back.nu_n, res.nu_n) and back.whirl == res.whirl
        assert back.zones == res.zones and back.crossings == res.crossings
        assert np.array_equal(back.tongue_unstable, res.tongue_unstable)
        assert back.box == res.box and back.method == res.method
