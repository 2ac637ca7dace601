"""Campbell diagram: the at-speed frequencies, each mode tracked by its shape, with the zones.

At every speed ratio nu the constant-coefficient part at the torque ``gamma`` (eqs 35-37, as
:func:`.frequencies.natural_frequencies` solves it) gives the exponents s and eigenvectors
of the model's coordinates. The modes of one speed are matched to those of the speed before
by the modal assurance criterion (MAC, ``|a^H b|^2 / (|a|^2 |b|^2)`` of the displacement
eigenvectors), one to one by the assignment that maximizes the summed MAC: a line keeps its
mode's shape through a crossing, and through a veering steps with the shape where the
speed step is coarser than the veering, instead of being re-sorted by frequency. A line's
smallest MAC between neighbouring speeds is kept (``mac_min``): below 0.5 the step is too
coarse for the shapes to be followed, and the result says so.

The diagram's excitation lines are nu_n = k nu (k = 1, 2, 4). A Hooke joint varies the
coefficients at 2 nu, so the principal zone of mode i and order k (eq 39, ``nu_i / k``)
lies where the mode's line crosses the k x line, and the combination zone of order k of
modes i and j (eq 40) where the mean ``(nu_i +- nu_j) / 2`` of their lines crosses it. The
forced response of order 1 (eq 41) is at the 2 x line's crossing. :func:`campbell_diagram`
adds the Floquet zones of the same model at the same torque (unstable intervals in nu, each
with its label) and a strip chart of the tongues from zero torque to above it.

Whirl: as :func:`.frequencies.natural_frequencies` (the bearing-end orbit's sense);
``torsion`` for a mode whose kinetic energy lies mostly in the torsional coordinates of a
model that has them (:mod:`.root_spin`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ujoint import sweep
from ujoint.cases import check_nu
from ujoint.errors import InputError
from ujoint.results import Result

from .frequencies import _first_order, lateral_share, whirl_of
from .system import LinearModel

# below this MAC between neighbouring speeds a line is not followed (a finer step is needed)
MAC_FOLLOWED = 0.5
# the excitation lines drawn: the shaft speed's multiples
ORDERS = (1, 2, 4)


def mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The modal assurance matrix of the columns of ``a`` against those of ``b``."""
    num = np.abs(a.conj().T @ b) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    return num / np.maximum(den, 1e-300)


def track(shapes: list[np.ndarray]) -> tuple[list[np.ndarray], np.ndarray]:
    """Column orders that follow each mode of ``shapes[0]`` through the list (each entry an
    (n, m) array of shapes at one speed), and every line's smallest MAC between
    neighbouring speeds. ``orders[k][j]``: the column at speed k of line j."""
    from scipy.optimize import linear_sum_assignment

    m = shapes[0].shape[1]
    orders = [np.arange(m)]
    mac_min = np.ones(m)
    for prev, cur in zip(shapes[:-1], shapes[1:]):
        a = prev[:, orders[-1]]
        M = mac(a, cur)
        rows, cols = linear_sum_assignment(-M)
        order = cols[np.argsort(rows)]
        mac_min = np.minimum(mac_min, M[np.arange(m), order])
        orders.append(order)
    return orders, mac_min


def _modes(model: LinearModel, nu: float, gamma: float):
    """(nu_n, damping ratio, whirl, shapes) of the n modes at speed nu: the n exponents of
    largest imaginary part (a mode past critical damping counts with nu_n = 0)."""
    M, C, K = model.constant_physical(nu, gamma)
    n = M.shape[0]
    s, vec = np.linalg.eig(_first_order(M, C, K))
    pick = np.argsort(-s.imag)[:n][::-1]  # ascending frequency
    s, shapes = s[pick], vec[:n, pick]
    whirl = np.array(whirl_of(model, shapes), dtype=object)
    if getattr(model, "n_base", n) < n:  # torsional coordinates: their energy share decides
        whirl[lateral_share(model, M, shapes) < 0.5] = "torsion"
    return np.maximum(s.imag, 0.0), -s.real / np.maximum(np.abs(s), 1e-300), whirl, shapes


def _modes_chunk(model, gamma, nus):
    return [_modes(model, nu, gamma) for nu in nus]


@dataclass
class CampbellResult(Result):
    """At-speed frequencies against nu, tracked by shape: ``nu_n[k, j]`` is line j at
    ``nu[k]`` (lines numbered by frequency at the first speed), with its damping ratio and
    whirl; ``mac_min[j]`` the smallest MAC along line j. With the zones
    (:func:`campbell_diagram`): ``zones`` the unstable intervals at ``gamma`` (rows of
    :class:`ujoint.rows.ZoneInterval` as dicts), ``crossings`` each zone's crossing point
    (nu, k nu) of its line with its k x line (None: none on the diagram), ``tongue_gamma`` / ``tongue_unstable`` the strip chart
    (``(len(tongue_gamma), len(nu))``), ``flutter_gamma`` the section-5 flutter onset at
    every speed (inf: none below the chart's top), ``box`` = (nu_lo, nu_hi, gamma_max)."""

    case: str
    model: str
    nu: np.ndarray
    nu_n: np.ndarray
    forward: np.ndarray
    gamma: float = 0.0
    damping_ratio: np.ndarray | None = None
    whirl: list = field(default_factory=list)  # per speed, per line
    mac_min: np.ndarray | None = None
    zones: list = field(default_factory=list)
    crossings: list = field(default_factory=list)
    tongue_gamma: np.ndarray | None = None
    tongue_unstable: np.ndarray | None = None
    flutter_gamma: np.ndarray | None = None
    box: tuple = ()
    rpm_per_nu: float = float("nan")
    orders: tuple = ORDERS  # the excitation lines drawn
    method: str | None = None  # the Floquet engine of the zones and the tongues

    @property
    def followed(self) -> bool:
        """Every line followed from speed to speed (MAC above :data:`MAC_FOLLOWED`)."""
        return self.mac_min is None or bool(np.all(self.mac_min >= MAC_FOLLOWED))

    def line_whirl(self, j: int) -> str:
        """The whirl of line j over most of the speeds."""
        w = [row[j] for row in self.whirl]
        return max(set(w), key=w.count) if w else ("forward" if self.forward[:, j].mean() > 0.5
                                                   else "backward")

    def plot(self, ax=None, n_modes=None):
        from .plotting import plot_campbell

        return plot_campbell(self, ax=ax, n_modes=n_modes)

    def _view(self):
        v = {"case": self.case, "model": self.model, "gamma": self.gamma,
             "nu": [float(self.nu[0]), float(self.nu[-1]), len(self.nu)]}
        if self.mac_min is not None:
            v["followed"] = self.followed
            v["lines"] = [{"line": j + 1, "nu_n": [float(self.nu_n[0, j]), float(self.nu_n[-1, j])],
                           "whirl": self.line_whirl(j), "mac_min": float(self.mac_min[j])}
                          for j in range(self.nu_n.shape[1])]
        if self.zones:
            v["zones"] = [{"label": z["label"], "nu_lo": z["nu_lo"], "nu_hi": z["nu_hi"],
                           "crossing": None if c is None else c[0]}
                          for z, c in zip(self.zones, self.crossings)]
        return v


def campbell(model: LinearModel, nus, gamma: float = 0.0) -> CampbellResult:
    """At-speed frequencies of ``model`` at every speed of ``nus`` (increasing) and the
    torque ``gamma``, each mode tracked by its shape (module docstring); a sweep, chunks of
    32 speeds."""
    nus = np.atleast_1d(np.asarray(nus, dtype=float))
    check_nu(nus, "campbell: nu", allow_zero=True)
    if nus.ndim != 1 or len(nus) < 2 or np.any(np.diff(nus) <= 0):
        raise InputError("campbell: nu must be at least 2 strictly increasing speeds")
    if not (np.isfinite(gamma) and gamma >= 0):
        raise InputError(f"campbell: gamma must be finite and >= 0, got {gamma!r}")
    rows = sweep.map(_modes_chunk, [float(x) for x in nus], common=(model, float(gamma)),
                     chunk=32, label=f"Campbell {model.name}")
    orders, mac_min = track([r[3] for r in rows])
    nu_n = np.array([r[0][o] for r, o in zip(rows, orders)])
    zeta = np.array([r[1][o] for r, o in zip(rows, orders)])
    whirl = [list(r[2][o]) for r, o in zip(rows, orders)]
    return CampbellResult(
        case=model.case.name, model=model.name, nu=nus, nu_n=nu_n,
        forward=np.array([[w == "forward" for w in row] for row in whirl]),
        gamma=float(gamma), damping_ratio=zeta, whirl=whirl, mac_min=mac_min,
        rpm_per_nu=float(model.case.rpm(1.0)))


def zone_line(result: CampbellResult, zone: dict) -> tuple[np.ndarray, int] | None:
    """The Campbell line on which ``zone`` (a zone row) emanates and its order k: the mode's
    line (principal), the mean of the two modes' lines (sum, difference: half their sum or
    difference), in the numbering of eqs 39-40 (ascending frequency at the zone's centre);
    None for flutter."""
    kind, modes, k = zone["kind"], list(zone["modes"]), int(zone["order"])
    if kind not in ("principal", "sum", "difference"):
        return None
    centre = 0.5 * (zone["nu_lo"] + zone["nu_hi"])
    at = int(np.argmin(np.abs(result.nu - centre)))
    rank = np.argsort(result.nu_n[at])  # line of the i-th lowest frequency there
    lines = [int(rank[i - 1]) for i in modes]
    if kind == "principal":
        return result.nu_n[:, lines[0]], k
    a, b = result.nu_n[:, lines[0]], result.nu_n[:, lines[1]]
    return (0.5 * (a + b) if kind == "sum" else 0.5 * np.abs(b - a)), k


def crossing(result: CampbellResult, zone: dict) -> float | None:
    """The speed at which ``zone``'s emanation line crosses the k x line (eqs 39-40 at
    speed): the root of ``line(nu) - k nu`` nearest the zone's centre, by linear
    interpolation between the diagram's speeds; None where none lies on the diagram."""
    found = zone_line(result, zone)
    if found is None:
        return None
    line, k = found
    f = line - k * result.nu
    centre = 0.5 * (zone["nu_lo"] + zone["nu_hi"])
    idx = np.nonzero(np.sign(f[:-1]) * np.sign(f[1:]) <= 0)[0]
    if not len(idx):
        return None
    roots = [result.nu[i] - f[i] * (result.nu[i + 1] - result.nu[i]) / (f[i + 1] - f[i])
             if f[i + 1] != f[i] else result.nu[i] for i in idx]
    return float(min(roots, key=lambda r: abs(r - centre)))


def campbell_diagram(model: LinearModel, nus, gamma: float, box: tuple | None = None,
                     n_tongue: int = 25, n_scan: int | None = None,
                     method: str = "monodromy") -> CampbellResult:
    """:func:`campbell` at ``gamma`` with the same model's Floquet zones at ``gamma`` over
    the diagram's speeds (:func:`.stability.zones`, ``n_scan`` points, default four per
    diagram speed and at least 2001), each zone's crossing, the strip chart of the tongues
    on the diagram's speeds from 0 to 1.25 ``gamma`` (``n_tongue`` torques) and the
    section-5 flutter onset at every speed (:func:`.flutter.flutter_gamma`). ``box``:
    (nu_lo, nu_hi, gamma_max) of the operating range drawn (default: 0 to the case's
    nu_max and gamma_max). ``method``: the Floquet engine of the zones and the chart."""
    from .flutter import flutter_gamma
    from .stability import chart, zones

    res = campbell(model, nus, gamma)
    c = model.case
    lo = float(res.nu[0]) if res.nu[0] > 0 else float(res.nu[1])
    scan = n_scan or max(2001, 4 * len(res.nu))
    found = zones(model, gamma, lo, float(res.nu[-1]), n_scan=scan, method=method)
    res.zones = [iv.as_dict() for iv in found.intervals]
    # each crossing as the point (nu, k nu) the diagram marks
    res.crossings = [None if (x := crossing(res, z)) is None else [x, int(z["order"]) * x]
                     for z in res.zones]
    top = 1.25 * gamma if gamma > 0 else 1.25 * c.gamma_max
    gammas = np.linspace(0.0, top, n_tongue)
    nu_pos = np.where(res.nu > 0, res.nu, lo)
    ch = chart(model, nu_pos, gammas, method=method)
    res.tongue_gamma, res.tongue_unstable = gammas, ch.unstable
    res.flutter_gamma = np.array([flutter_gamma(model, float(x), gamma_max=top, n_scan=61)
                                  for x in nu_pos])
    res.box = tuple(float(x) for x in (box or (0.0, c.nu_max, c.gamma_max)))
    res.method = method
    return res
