"""What the Exudyn beam's first bending pair converges to: an independent closed form.

Eq 34 is the pinned-spring Euler-Bernoulli beam. The multibody machine at rest differs from
it in two ways that act on one plane only, and the beam converges to the closed form that
includes them, not to eq 34:

* **Root rotary inertia in the plane of the driving arm a1.** The driven shaft's root turns
  about the cross arms a1 (cross and shaft together, relative to the held driving shaft) and
  a2 (the shaft alone). a2 is perpendicular to the shaft, a1 is not: with
  ``a1 = R0^T e_X = (cos a0, sin a0 sin d0, sin a0 cos d0)`` (``R0 = Ry(a0) Rx(d0)``, the
  convention of docs/multibody.md) a turn ``r1`` about a1 is a root slope
  ``theta = r1 cos chi`` plus a spin ``r1 sin chi`` (``sin chi = a1_z``). So the slope
  ``theta`` of the a1 plane (displacements along ``(-sin phi, cos phi)``, ``tan phi =
  a1_y / a1_x``: the y-plane to 1.75 deg at the cases' 10/10 deg joint) carries the root
  inertia ``I_r = ic / cos^2 chi + tan^2 chi J_eff(omega)``: the cross's isotropic inertia
  ``ic``, and the shaft's polar inertia driven at its root through its own torsion,
  ``J_eff = Jz tan(kappa l) / (kappa l)``, ``kappa = omega sqrt(jp / GJ)`` (fixed-free
  torsion wave; about 1.2 Jz for the automotive bending pair). Root condition:
  ``EI psi'(0) + omega^2 I_r psi(0) = 0``. The a2 plane has none.
* **The springs along the fixed x, y axes** couple the two planes, which are turned by phi
  (a few 1e-6 here); the 8 x 8 determinant below carries that exactly.

Beam: Timoshenko, shear stiffness ``s k G A`` and bending rotary inertia ``r jp / 2`` per
length, with the model's factors (s, r) of each ``beam_theory`` (``"euler-bernoulli"`` is
(100, 1e-3), so it keeps 1.3e-4 of the automotive tube's shear shift). With s -> infinity,
r = 0, a straight joint and ic = 0 the determinant is eq 34 (checked below).

Measured (automotive, y plane, case joint, ``euler-bernoulli``): closed form 1.562748 (eq 34:
1.564542; cross alone -2.3e-4, Hooke spin alone -7.9e-4); Exudyn 8 / 16 / 32 / 64 / 128
elements 1.597862 / 1.571499 / 1.564934 / 1.563295 / 1.562885, errors +2.247, +0.560,
+0.140, +0.035, +0.0087 %: second order (x 4.0 per halving), Richardson 64/128 1.5627482.
The test uses 16 and 32 elements (0.5 s a case): their errors fall by 4.003 in every case
below and their Richardson value lies 1.2-1.5e-6 below the closed form, so the tolerance
1e-5 leaves a factor 7 and still rejects each alternative by more than 5x (automotive y
plane, Richardson against: eq 34 +1.2e-3; no Hooke spin +7.8e-4; no cross +2.1e-4; a
rigid-torsion J_eff = Jz +1.1e-4).
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from multibody import make_model
from multibody.frequencies import natural_frequencies
from multibody.model import _THEORY
from reduced_models.galerkin import spring_roots

TOL = 1e-5


def _a1(alpha0, delta0):
    return np.array([math.cos(alpha0), math.sin(alpha0) * math.sin(delta0),
                     math.sin(alpha0) * math.cos(delta0)])


class Closed:
    """Bending frequencies (nu = omega / Omega0) of the beam on the Hooke joint and springs."""

    def __init__(self, case, theory="euler-bernoulli", cross_inertia=None, hooke=True,
                 rigid_torsion=False, factors=None):
        c = case
        s, r = _THEORY[theory] if factors is None else factors
        self.EI, self.rhoA, self.l = c.bending_stiffness, c.mass_per_length, c.length
        self.kGA = s * c.shear_correction * c.shear_modulus * c.area
        self.jp, self.GJ = c.polar_inertia_per_length, c.torsional_stiffness
        self.rhor = 0.5 * self.jp * r
        self.omega0 = c.omega0
        a1 = _a1(c.alpha0, c.delta0)
        self.sin_chi2 = a1[2] ** 2
        phi = math.atan2(a1[1], a1[0])
        d = np.array([[-math.sin(phi), math.cos(phi)], [math.cos(phi), math.sin(phi)]]).T
        self.K = d.T @ np.diag([c.kx, c.ky]) @ d  # planes (a1, a2)
        self.ic = 0.01 * c.Jz if cross_inertia is None else cross_inertia
        self.hooke, self.rigid_torsion = hooke, rigid_torsion

    def root_inertia(self, omega):
        cos2 = 1.0 - self.sin_chi2
        kl = omega * math.sqrt(self.jp / self.GJ) * self.l
        jeff = self.jp * self.l * (1.0 if self.rigid_torsion else math.tan(kl) / kl)
        return self.ic / cos2 + (self.sin_chi2 / cos2) * jeff * self.hooke

    def _basis(self, omega):
        EI, kGA, rhoA, rhor, l = self.EI, self.kGA, self.rhoA, self.rhor, self.l
        b = omega**2 * (kGA * rhor + rhoA * EI)
        c = rhoA * omega**2 * (rhor * omega**2 - kGA)
        disc = math.sqrt(b * b - 4.0 * kGA * EI * c)
        mu = math.sqrt((-b + disc) / (2.0 * kGA * EI))
        lam = math.sqrt((b + disc) / (2.0 * kGA * EI))
        cc = rhoA * omega**2 / kGA
        fm, fl = (mu * mu + cc) / mu, (cc - lam * lam) / lam

        def at(z):  # rows w, psi, psi'; columns cosh, sinh, cos, sin solutions
            ch, sh, co, si = math.cosh(mu * z), math.sinh(mu * z), math.cos(lam * z), math.sin(lam * z)
            return np.array([[ch, sh, co, si], [fm * sh, fm * ch, fl * si, -fl * co],
                             [fm * mu * ch, fm * mu * sh, fl * lam * co, fl * lam * si]])
        f0 = rhoA * omega**2  # shear force kGA (w' - psi), without the cancellation in w' - psi
        q = np.array([-f0 / mu * math.sinh(mu * l), -f0 / mu * math.cosh(mu * l),
                      -f0 / lam * math.sin(lam * l), f0 / lam * math.cos(lam * l)])
        return at(0.0), at(l), q

    def matrix(self, nu, planes=(0, 1)):
        omega = nu * self.omega0
        B0, Bl, q = self._basis(omega)
        ir = (self.root_inertia(omega), 0.0)
        n = len(planes)
        M = np.zeros((4 * n, 4 * n))
        for i, p in enumerate(planes):
            cols, r = slice(4 * i, 4 * i + 4), 4 * i
            M[r, cols] = B0[0]                                          # w(0) = 0
            M[r + 1, cols] = self.EI * B0[2] + omega**2 * ir[p] * B0[1]  # root moment
            M[r + 2, cols] = self.EI * Bl[2]                            # no end moment
            M[r + 3, cols] = q + self.K[p, p] * Bl[0]                   # shear = spring
            for j, o in enumerate(planes):
                if o != p:
                    M[r + 3, 4 * j:4 * j + 4] = self.K[p, o] * Bl[0]
        return M / np.max(np.abs(M), axis=1, keepdims=True)

    def _det(self, nu, planes=(0, 1)):
        return np.linalg.det(self.matrix(nu, planes))

    def _roots(self, lo, hi, n, planes):
        grid = np.linspace(lo, hi, n)
        v = np.array([self._det(x, planes) for x in grid])
        return [brentq(self._det, grid[i], grid[i + 1], args=(planes,), xtol=1e-14, rtol=1e-14)
                for i in np.nonzero(np.sign(v[:-1]) != np.sign(v[1:]))[0]]

    def bending_pair(self):
        """{"y-plane": nu, "x-plane": nu}: the first bending root of each plane (a1 plane,
        y-like; a2 plane, x-like), the planes first apart, then the coupled determinant."""
        apart = [self._roots(1.2, 1.8, 601, (p,)) for p in (0, 1)]
        apart = [r[0] for r in apart]
        # the springs' coupling moves the roots by a few 1e-6 and only apart: a margin of
        # 1e-4, and a step of 1e-6 or a 200th of the gap, bracket both
        lo, hi = min(apart) * (1 - 1e-4), max(apart) * (1 + 1e-4)
        step = max(1e-6 * lo, abs(apart[0] - apart[1]) / 200)
        both = self._roots(lo, hi, int((hi - lo) / step) + 2, (0, 1))
        assert len(both) == 2, both
        # the coupled root nearer each plane's own root is that plane's mode
        y = min(both, key=lambda x: abs(x - apart[0]))
        return {"y-plane": y, "x-plane": both[1] if y == both[0] else both[0]}


def _exudyn_pair(case, theory, n, cross_inertia=None):
    r = natural_frequencies(make_model("exudyn-beam", case, elements=n, beam_theory=theory,
                                       cross_inertia=cross_inertia), n_modes=4)
    return dict(zip(r.extras["kind"][2:], r.nu_n[2:]))


def test_closed_form_is_eq34_in_the_paper_limit(automotive, lab):
    """Straight joint, no cross inertia, shear stiffness x 1e12, no rotary inertia: the
    8 x 8 determinant gives the roots of eq 34 in each plane."""
    for case in (automotive, lab):
        straight = case.replace(alpha0=0.0, delta0=0.0)
        pair = Closed(straight, cross_inertia=0.0, factors=(1e12, 0.0)).bending_pair()
        assert pair["x-plane"] == pytest.approx(spring_roots(case.kx_beam, 2)[1] ** 2 / math.pi**2,
                                                rel=1e-9)
        assert pair["y-plane"] == pytest.approx(spring_roots(case.ky_beam, 2)[1] ** 2 / math.pi**2,
                                                rel=1e-9)


CASES = [  # (case, beam theory, joint override in degrees or None, cross inertia / Jz or None)
    ("automotive", "euler-bernoulli", None, None),   # measured 1.5633 at 64 elements
    ("automotive", "timoshenko", None, None),        # the default model
    ("automotive", "euler-bernoulli", (20.0, 5.0), 0.05),  # both terms larger, other ratio
    ("lab", "timoshenko", None, None),
]


@pytest.mark.parametrize("name, theory, joint, ic", CASES)
def test_beam_converges_to_closed_form_with_root_inertia(name, theory, joint, ic, request):
    # the beam at rest with its torsion elastic (the closed form's free torsional end)
    case = request.getfixturevalue(name).with_idealization(torsion="elastic")
    if joint is not None:
        case = case.replace(alpha0=math.radians(joint[0]), delta0=math.radians(joint[1]))
    cross = None if ic is None else ic * case.Jz
    exact = Closed(case, theory, cross_inertia=cross).bending_pair()
    coarse, fine = (_exudyn_pair(case, theory, n, cross) for n in (16, 32))
    for kind in ("x-plane", "y-plane"):
        e16, e32 = coarse[kind] / exact[kind] - 1.0, fine[kind] / exact[kind] - 1.0
        assert 3.9 < e16 / e32 < 4.1, (kind, e16, e32)  # second order, from above
        richardson = (4.0 * fine[kind] - coarse[kind]) / 3.0
        assert richardson == pytest.approx(exact[kind], rel=TOL), (kind, richardson, exact)
    if name != "automotive":
        return
    # the alternatives are rejected: each moves the y-plane root by >= 5 TOL
    richardson = (4.0 * fine["y-plane"] - coarse["y-plane"]) / 3.0
    alternatives = {
        "eq 34": spring_roots(case.ky_beam, 2)[1] ** 2 / math.pi**2,
        "no Hooke spin": Closed(case, theory, cross, hooke=False).bending_pair()["y-plane"],
        "no cross": Closed(case, theory, cross_inertia=0.0).bending_pair()["y-plane"],
        "rigid torsion": Closed(case, theory, cross, rigid_torsion=True).bending_pair()["y-plane"],
    }
    for what, nu in alternatives.items():
        assert abs(richardson / nu - 1.0) > 5 * TOL, (what, nu, richardson)
