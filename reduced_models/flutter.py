"""Flutter (section 5): eigenvalues of the constant-coefficient systems eqs 35-37.

Eigenvalues ``lambda`` are per unit tau (the paper's convention: ``x ~ exp(lambda tau)``),
so ``Re lambda * 2 pi`` is the growth exponent per driving revolution.

The flutter boundary Gamma_f(nu) is the smallest Gamma > 0 at which the largest real part
crosses zero, found by a logarithmic scan in Gamma followed by Brent's method (relative
accuracy 1e-10). :func:`pair_flutter_boundary` gives it per mode pair: the at-rest modes,
ascending, are taken in consecutive pairs (bearing pair, first bending pair, ...: the x- and
y-plane modes of one order, which assumes the split within a pair is smaller than the gap to
the next), and each eigenvalue belongs to the pair of the at-rest mode that carries most of
its eigenvector's energy. A real part counts as positive only above ``tol * max|lambda|`` with
``tol = 1e-11`` (the eigenvalue round-off is ~1e-15 |lambda|), so an undamped conservative
system at Gamma = 0 is not reported unstable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ujoint import sweep
from ujoint.cases import check_nu
from ujoint.errors import InputError
from ujoint.results import Result
from ujoint.rows import PairThreshold, value

from .frequencies import _first_order, dominant_modes, lateral_pairs, modes_at_rest
from .system import LinearModel

TOL = 1e-11


def flutter_eigenvalues(model: LinearModel, nu: float, gamma: float) -> np.ndarray:
    """Eigenvalues of eq 35 (rigid) or eq 36 (flexible), per unit tau."""
    check_nu(nu)
    M, C, K = model.coefficients(nu, gamma).constant()
    return np.linalg.eigvals(_first_order(M, C, K))


def growth_margin(model: LinearModel, nu: float, gamma: float) -> float:
    """max Re lambda minus the round-off allowance; > 0 means flutter."""
    lam = flutter_eigenvalues(model, nu, gamma)
    return float(np.max(lam.real) - TOL * np.max(np.abs(lam)))


def flutter_gamma(model: LinearModel, nu: float, gamma_max: float = 1.0, n_scan: int = 241,
                  gamma_min: float = 1e-9) -> float:
    """Gamma_f(nu): onset of flutter in (gamma_min, gamma_max]; ``inf`` if none, and
    ``gamma_min`` if the system is already unstable there (e.g. with zero damping)."""
    grid = np.geomspace(gamma_min, gamma_max, n_scan)
    prev_g = None
    for g in grid:
        if growth_margin(model, nu, g) > 0:
            if prev_g is None:
                return float(g)
            return float(brentq(lambda x: growth_margin(model, nu, x), prev_g, g, rtol=1e-10))
        prev_g = g
    return float("inf")


@dataclass
class FlutterResult(Result):
    """Gamma_f at every speed of ``nu`` (``inf``: no flutter up to the scan's gamma_max);
    ``nu_box``, ``gamma_box``: the case's practical range."""

    case: str
    model: str
    nu: np.ndarray
    gamma_f: np.ndarray
    gamma_box: float
    nu_box: float

    def _view(self):
        return {
            "case": self.case,
            "model": self.model,
            "nu": [float(x) for x in self.nu],
            "gamma_f": [None if not np.isfinite(g) else float(g) for g in self.gamma_f],
        }

    def outside_box(self) -> bool:
        """True if no flutter occurs in nu <= nu_box, Gamma <= gamma_box."""
        inside = self.nu <= self.nu_box
        return bool(np.all(self.gamma_f[inside] > self.gamma_box))

    def plot(self, ax=None, label=None):
        from .plotting import plot_flutter

        return plot_flutter(self, ax=ax, label=label)


def _flutter_chunk(model, gamma_max, nus):
    return [flutter_gamma(model, nu, gamma_max) for nu in nus]


def _boundary_sweep(chunk_fn, model, nus, gamma_max, who, chunk):
    """Checked speeds and ``chunk_fn`` over them through the sweep interface."""
    nus = np.atleast_1d(np.asarray(nus, dtype=float))
    check_nu(nus, f"{who}: nu")
    if not (np.isfinite(gamma_max) and gamma_max > 1e-9):
        raise InputError(f"{who}: gamma_max must be finite and > 1e-9, got {gamma_max!r}")
    return nus, sweep.map(chunk_fn, [float(x) for x in nus], common=(model, float(gamma_max)),
                          chunk=chunk, label=f"{who} {model.name}")


def flutter_boundary(model: LinearModel, nus, gamma_max: float = 1.0) -> FlutterResult:
    """Gamma_f at every speed in ``nus``, through the sweep interface (chunks of 8)."""
    nus, gamma_f = _boundary_sweep(_flutter_chunk, model, nus, gamma_max, "flutter_boundary", 8)
    return FlutterResult(
        case=model.case.name,
        model=model.name,
        nu=nus,
        gamma_f=np.array(gamma_f, dtype=float),
        gamma_box=model.case.gamma_max,
        nu_box=model.case.nu_max,
    )


def _pair_margins(model: LinearModel, nu: float, gamma: float, rest, pair_of):
    """Largest Re lambda minus the round-off allowance, per lateral mode pair (-inf: no
    member); ``pair_of``: :func:`.frequencies.lateral_pairs` of the at-rest modes."""
    M, C, K = model.coefficients(nu, gamma).constant()
    lam, X = np.linalg.eig(_first_order(M, C, K))
    idx, _ = dominant_modes(model, X, nu, rest)
    n_pairs = int(pair_of.max()) + 1
    out = np.full(n_pairs, -np.inf)
    allowance = TOL * np.max(np.abs(lam))
    p_of = pair_of[idx]
    for p in range(n_pairs):
        sel = p_of == p
        if np.any(sel):
            out[p] = np.max(lam.real[sel]) - allowance
    return out


def pair_flutter_gamma(model: LinearModel, nu: float, gamma_max: float = 1.0, n_scan: int = 161,
                       gamma_min: float = 1e-9, rtol: float = 1e-6) -> np.ndarray:
    """Gamma_f(nu) of every mode pair (``inf``: no flutter up to gamma_max; ``gamma_min``:
    already unstable there), by a logarithmic scan and bisection on the pair's sign (the
    classification can switch between pairs, so no continuity is assumed)."""
    rest = modes_at_rest(model)
    pair_of = lateral_pairs(model, rest)
    n_pairs = int(pair_of.max()) + 1
    grid = np.geomspace(gamma_min, gamma_max, n_scan)
    out = np.full(n_pairs, np.inf)
    prev = None
    for g in grid:
        m = _pair_margins(model, nu, g, rest, pair_of)
        for p in np.nonzero((m > 0) & ~np.isfinite(out))[0]:
            if prev is None:
                out[p] = g
                continue
            lo, hi = prev, g
            while hi - lo > rtol * hi:
                mid = np.sqrt(lo * hi)
                if _pair_margins(model, nu, mid, rest, pair_of)[p] > 0:
                    hi = mid
                else:
                    lo = mid
            out[p] = hi
        if np.all(np.isfinite(out)):
            break
        prev = g
    return out


NEAR_CRITICAL = (0.9, 0.99, 0.999)  # fractions of the first bending critical speed


def flutter_speeds(case, n: int = 12) -> np.ndarray:
    """Speeds at which to look for the lowest flutter torque of a case: ``n`` from
    min(0.003, nu_max / 30) to nu_max, geometrically, and, where the first bending critical
    speed lies below nu_max, three just below it (:data:`NEAR_CRITICAL`): with material
    damping the first pair's threshold falls linearly towards that speed (docs/flutter.md),
    so a coarse grid would miss its lowest value."""
    from .flexible import FlexibleLinear
    from .frequencies import natural_frequencies

    nus = np.geomspace(min(0.003, case.nu_max / 30), case.nu_max, n)
    crit = float(natural_frequencies(FlexibleLinear(case, 2)).nu_n[2])
    if crit < case.nu_max:
        nus = np.unique(np.concatenate([nus, crit * np.array(NEAR_CRITICAL)]))
    return nus


def follower_flutter_limit(case) -> float:
    """The flutter torque of the n-th bending pair as n -> infinity, without material
    damping, at low speed (closed form; docs/flutter.md): ``inf`` where there is no limit
    (material damping, whose rate grows with the mode, or the conservative semitangential
    load).

    High bending modes see the bearing as a free end (the spring's stiffness is negligible
    beside theirs): pinned-free shapes, ``phi(l)^2 = 2`` and ``phi'(l)^2 = 2 lambda^2`` against
    a modal mass ``rho A l / 2``, and the two planes' modes coincide. The bearing dampers then
    give every pair the decay rates ``sigma_x = 2 cx / (rho A l)``, ``sigma_y = 2 cy /
    (rho A l)``, the same for all n; the torque's circulatory coupling of the pair, ``(2 f -
    1) (T0 / 2) phi'(l)^2`` (f the load's tangent share, docs/torque.md), makes the growth
    ``g = |2 f - 1| T0 / (l sqrt(EI rho A))``, also the same for all n. The pair flutters when
    ``g^2 = sigma_x sigma_y``: ``T0 = 2 sqrt(cx cy) sqrt(EI / rho A) / |2 f - 1|``, i.e.
    ``Gamma_inf = sqrt(cx cy) sqrt(EI / rho A) / (|2 f - 1| J Omega0^2)``."""
    from ujoint.cases import LOAD_TANGENT_SHARE

    share = abs(2.0 * LOAD_TANGENT_SHARE[case.load] - 1.0)
    if case.material_damping_ratio > 0 or share == 0.0 or case.torque_form == "paper":
        return float("inf")
    c = math.sqrt(case.cx * case.cy) * math.sqrt(case.bending_stiffness / case.mass_per_length)
    return c / (share * case.J * case.omega0**2)


@dataclass
class PairFlutterResult(Result):
    """Gamma_f per lateral mode pair: ``gamma_f[i, p]`` at ``nu[i]``; pair 0 = the bearing
    (rigid-like) pair, pair j the j-th bending pair; ``limit``: the closed-form onset of the
    pairs as their number grows (:func:`follower_flutter_limit`; inf: none)."""

    case: str
    model: str
    nu: np.ndarray
    gamma_f: np.ndarray
    pair_nu_n: np.ndarray  # (pairs, 2): the at-rest frequencies of each pair
    box_nu: float = float("nan")
    box_gamma: float = float("nan")
    limit: float = float("inf")

    def threshold(self):
        """Lowest Gamma_f over the speeds, per pair."""
        return np.min(self.gamma_f, axis=0)

    def where(self):
        """Speed at which each pair's lowest Gamma_f is reached (nan: no flutter)."""
        i = np.argmin(self.gamma_f, axis=0)
        return np.where(np.isfinite(self.threshold()), self.nu[i], np.nan)

    def onset(self, pairs=None) -> dict:
        """The lowest flutter torque over every pair (or those of ``pairs``) and speed, and
        where it is set."""
        t = self.threshold().copy()
        if pairs is not None:
            keep = np.zeros(len(t), bool)
            keep[[p for p in pairs if p < len(t)]] = True
            t[~keep] = np.inf
        if not np.any(np.isfinite(t)):
            return {"gamma": None, "pair": None, "nu": None, "nu_n": None}
        p = int(np.argmin(t))
        return {"gamma": float(t[p]), "pair": p, "nu": float(self.where()[p]),
                "nu_n": [float(x) for x in self.pair_nu_n[p] if np.isfinite(x)]}

    def pair_thresholds(self) -> list:
        """One :class:`ujoint.rows.PairThreshold` per pair."""
        return [PairThreshold(pair=p, nu_n=tuple(value(x) for x in self.pair_nu_n[p]),
                              threshold=value(t), at_nu=value(w))
                for p, (t, w) in enumerate(zip(self.threshold(), self.where()))]

    def _view(self):
        num = value
        return {"case": self.case, "model": self.model, "nu": [float(x) for x in self.nu],
                "pair_nu_n": self.pair_nu_n.tolist(),  # null: no second mode in the pair
                "gamma_f": [[num(g) for g in row] for row in self.gamma_f],
                "pairs": [p.as_dict() for p in self.pair_thresholds()],
                "onset": self.onset(), "limit": num(self.limit)}

    def plot(self, ax=None):
        from .plotting import plot_pair_flutter

        return plot_pair_flutter(self, ax=ax)


def _pair_chunk(model, gamma_max, nus):
    return [pair_flutter_gamma(model, nu, gamma_max) for nu in nus]


def pair_flutter_boundary(model: LinearModel, nus, gamma_max: float = 1.0) -> PairFlutterResult:
    """:func:`pair_flutter_gamma` at every speed of ``nus`` (a sweep, chunks of 4)."""
    nus, rows = _boundary_sweep(_pair_chunk, model, nus, gamma_max, "pair_flutter_boundary", 4)
    rest = modes_at_rest(model)
    nu_n = rest[0][lateral_pairs(model, rest) >= 0]
    if len(nu_n) % 2:
        nu_n = np.append(nu_n, np.nan)
    return PairFlutterResult(case=model.case.name, model=model.name, nu=nus,
                             gamma_f=np.array(rows, dtype=float), pair_nu_n=nu_n.reshape(-1, 2),
                             box_nu=model.case.nu_max, box_gamma=model.case.gamma_max,
                             limit=follower_flutter_limit(model.case))
