"""Parametric stability (section 6): charts, unstable intervals and their labels.

Any linear model enters through :meth:`LinearModel.coefficients`. The paper's form is
linear in Gamma and scales with nu as M ~ nu^2, C0 ~ nu, Cp ~ nu^2, K ~ 1 (see
:mod:`system`), so two coefficient evaluations give the :class:`floquet.HillSystem` of a
whole (nu, Gamma) grid without a Python loop per point:

    q'' + (C0/nu + p2 Cp) q' + (K0 + p1 Kp + sin 2tau Ks + cos 2tau Kc + nu p2 Kr(1))/nu^2 q = 0

(all multiplied by M(1)^-1). The forcing does not enter stability.

A point is unstable when the spectral radius of its monodromy matrix exceeds
``1 + tol`` with ``tol = max(10 * error estimate, 1e-9)``; edges of unstable intervals are
found by Brent's method on ``rho(nu) - 1 - tol`` (``xtol`` 1e-7 in nu).

Labels (eqs 39-40): an interval whose centre is unstable already for the constant-
coefficient system (eqs 35-37) is ``flutter``; otherwise it is named after the lowest-order
emanation point inside it, computed from the natural frequencies at Gamma = 0 and the
interval's centre speed: principal ``nu_i / j``, sum ``(nu_i + nu_j) / 2k`` or difference
``(nu_j - nu_i) / 2k`` (the nearest one if none lies inside). The paper's Roman numerals
are not known here: ``comparisons.paper`` puts them on for a case that declares it is one of
the paper's machines.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ujoint import options, sweep
from ujoint.cases import check_nu
from ujoint.config import check_memory
from ujoint.errors import InputError, SolverError
from ujoint.results import Result, ZonesResult  # noqa: F401  (ZonesResult re-exported)
from ujoint.rows import ZoneInterval
from ujoint.rows import as_tuple as _tuple

from .floquet import FloquetResult, HillSystem, monodromy
from .flutter import growth_margin
from .frequencies import natural_frequencies
from .kinematics import speed_ratios
from .system import PERIOD, LinearModel

TOL_FLOOR = 1e-9


def unstable_tolerance(error_estimate: float) -> float:
    """How far above 1 the spectral radius must be to count as unstable."""
    return max(10 * error_estimate, TOL_FLOOR)


def point_tolerance(res) -> np.ndarray | float:
    """Each point's own unstable tolerance where the engine estimates each point's error
    (the decoupled engine), else the batch's; ``res``: a :class:`FloquetResult` or a
    :class:`ChartResult` (their ``point_error`` and ``error_estimate``). Why per point: the decoupled engine's bound of
    its neglected coupling is loose at low speed with heavy damping (measured: 5.7 on a
    spectral radius of 0.105 that Hill's method and the fixed-step engine agree on to
    1e-11), and the batch's largest estimate as every point's tolerance hid all 74 unstable
    points of a chart."""
    if res.point_error is None:
        return unstable_tolerance(res.error_estimate)
    return np.maximum(10 * np.asarray(res.point_error), TOL_FLOOR)


def _points(nu, gamma):
    """(nu, gamma) broadcast together, flat, and checked."""
    nu, gamma = np.broadcast_arrays(np.atleast_1d(np.asarray(nu, dtype=float)),
                                    np.atleast_1d(np.asarray(gamma, dtype=float)))
    nu, gamma = nu.ravel(), gamma.ravel()
    check_nu(nu)
    if np.any(~np.isfinite(gamma)) or np.any(gamma < 0):
        raise InputError("gamma must be finite and >= 0 at every point")
    return nu, gamma


def hill_system(model: LinearModel, nu, gamma) -> HillSystem:
    """The homogeneous part of ``model`` at the points (nu[p], gamma[p]) as a HillSystem."""
    nu, gamma = _points(nu, gamma)
    base, one = model.coefficients(1.0, 0.0), model.coefficients(1.0, 1.0)
    Minv = np.linalg.inv(base.M)
    a0, d0, form = base.alpha0, base.delta0, base.speed_ratio

    def k_term(name):
        b, g = Minv @ getattr(base, name), Minv @ (getattr(one, name) - getattr(base, name))
        return (b[None] + gamma[:, None, None] * g[None]) / (nu**2)[:, None, None]

    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        # Kr ~ nu (rotating damping): Kr(nu) / nu^2 = Kr(1) / nu
        rotating = bool(np.any(base.Kr) or np.any(one.Kr))  # a fifth term only if needed
        quartic = any(bool(np.any(getattr(pc, n))) for pc in (base, one) for n in ("K4s", "K4c"))
        K = np.stack([k_term(n) for n in ("K0", "Kp", "Ks", "Kc")]
                     + ([k_term("Kr") * nu[:, None, None]] if rotating else [])
                     + ([k_term("K4s"), k_term("K4c")] if quartic else []))
        C = np.stack([(Minv @ base.C0)[None] / nu[:, None, None],
                      np.broadcast_to(Minv @ base.Cp, (len(nu),) + base.Cp.shape)])
    bad = ~(np.isfinite(K).all(axis=(0, 2, 3)) & np.isfinite(C).all(axis=(0, 2, 3)))
    if np.any(bad):
        p = int(np.argmax(bad))
        raise InputError(f"the coefficients overflow at nu = {nu[p]:.3g}, gamma = {gamma[p]:.3g}"
                         " (speed too low or torque too high for this model)")

    def fK(t):
        t = np.asarray(t, dtype=float)
        p1, p2 = speed_ratios(t, a0, d0, form)
        rows = [np.ones_like(t), p1, np.sin(2 * t), np.cos(2 * t)]
        return np.stack(rows + ([p2] if rotating else [])
                        + ([np.sin(4 * t), np.cos(4 * t)] if quartic else []))

    def fC(t):
        t = np.asarray(t, dtype=float)
        return np.stack([np.ones_like(t), speed_ratios(t, a0, d0, form)[1]])

    return HillSystem(K, fK, C, fC, PERIOD)


METHODS = ("monodromy", "hill", "dop853")
DEFAULT_METHOD = "monodromy"


def engine_for(method: str):
    """The Floquet engine of a method name: ``monodromy`` (periodic block decoupling in the
    at-rest modal coordinates, :mod:`decoupled`; cost independent of the highest mode),
    ``hill`` (Hill's method, :mod:`hill`), ``dop853`` (the fixed-step reference,
    :func:`floquet.monodromy`)."""
    if method == "monodromy":
        from .decoupled import monodromy_decoupled

        return monodromy_decoupled
    if method == "hill":
        from .hill import hill_floquet

        return hill_floquet
    if method == "dop853":
        return monodromy
    raise InputError(f"unknown Floquet method {method!r}; choose from {', '.join(METHODS)}")


def engine_options(method: str, engine: dict, where: str = "floquet") -> dict:
    """``engine`` checked against ``method``'s options: a name no method reads is refused
    (:class:`ujoint.options.UnknownOption`); another method's option (``h_omega`` with
    ``hill``) is dropped with a warning, so callers may switch methods."""
    own = options.keywords(engine_for(method), skip=("sys",))
    others = set().union(*(options.keywords(engine_for(m), skip=("sys",)) for m in METHODS))
    return options.split(f"{where}(method={method!r})", engine, own, others)


def floquet(model: LinearModel, nu, gamma, method: str = DEFAULT_METHOD, **engine) -> FloquetResult:
    """Floquet analysis of ``model`` at the points (nu, gamma) (broadcast together), in
    this process, by ``method`` (see :func:`engine_for`); ``engine``: that method's
    options (:func:`engine_options`)."""
    engine = engine_options(method, engine)
    return engine_for(method)(hill_system(model, nu, gamma), **engine)


def chunk_points(n_dof: int) -> int:
    """Points per sweep chunk: about half a second of one core for any model size."""
    return max(128, 8192 // n_dof)


def _floquet_chunk(model, engine, points):
    r = floquet(model, points[0], points[1], **engine)
    r.monodromy = None
    return r


def floquet_sweep(model: LinearModel, nu, gamma, label="Floquet", method: str = DEFAULT_METHOD,
                  **engine) -> FloquetResult:
    """:func:`floquet` through the sweep interface (:mod:`ujoint.sweep`): the points are
    cut into chunks of :func:`chunk_points`, run in parallel and cached; the result is
    the same as one batch except that ``error_estimate`` is the largest of the chunks'."""
    if engine.get("keep_matrices"):
        raise InputError("floquet_sweep does not keep monodromy matrices; use floquet")
    nu, gamma = _points(nu, gamma)  # bad input fails here, not in a worker
    engine = {"method": method, **engine_options(method, engine, "floquet_sweep")}
    step = chunk_points(model.n_dof)
    chunks = [(nu[a:a + step].copy(), gamma[a:a + step].copy()) for a in range(0, len(nu), step)]
    parts = sweep.run(_floquet_chunk, chunks, common=(model, engine), label=label)
    errors = [getattr(p, "point_error", None) for p in parts]
    return FloquetResult(
        multipliers=np.concatenate([p.multipliers for p in parts]),
        spectral_radius=np.concatenate([p.spectral_radius for p in parts]),
        steps=np.concatenate([p.steps for p in parts]),
        error_estimate=max(p.error_estimate for p in parts),
        liouville_error=np.concatenate([p.liouville_error for p in parts]),
        period=parts[0].period,
        point_error=None if any(e is None for e in errors) else np.concatenate(errors))


# ---------------------------------------------------------------------------------------
@dataclass
class ChartResult(Result):
    """Spectral radius and growth on a (Gamma, nu) grid; arrays are (len(gamma), len(nu)).

    ``nu_box``, ``gamma_box``: the case's practical range (``nu_max``, ``gamma_max``);
    ``rpm_per_nu`` (rpm) and ``torque_per_gamma`` (N m): the case's scales of speed and
    torque, for the plot's secondary axes."""

    case: str
    model: str
    nu: np.ndarray
    gamma: np.ndarray
    spectral_radius: np.ndarray
    growth_per_revolution: np.ndarray
    error_estimate: float
    liouville_max: float
    steps_max: int
    nu_box: float
    gamma_box: float
    rpm_per_nu: float
    torque_per_gamma: float
    labels: list = field(default_factory=list)  # (label, nu_centre, gamma) for the plot
    label_zones: list = field(default_factory=list)  # per label: its zone (kind, modes, ...) or None
    point_error: np.ndarray | None = None  # each point's own error estimate, where known

    @property
    def tolerance(self) -> float:
        """The largest unstable tolerance of the chart (the batch's)."""
        return unstable_tolerance(self.error_estimate)

    @property
    def unstable(self) -> np.ndarray:
        """rho > 1 + tol, each point with its own tolerance where the engine gave one
        (:func:`point_tolerance`)."""
        return self.spectral_radius > 1.0 + point_tolerance(self)

    def _view(self):
        return {"case": self.case, "model": self.model,
                "nu": [float(self.nu[0]), float(self.nu[-1]), len(self.nu)],
                "gamma": [float(self.gamma[0]), float(self.gamma[-1]), len(self.gamma)],
                "unstable_fraction": float(self.unstable.mean()),
                "max_spectral_radius": float(self.spectral_radius.max()),
                "error_estimate": self.error_estimate, "liouville_max": self.liouville_max,
                "steps_max": self.steps_max,
                "labels": [{"label": l, "nu": n, "gamma": g} for l, n, g in self.labels]}

    def plot(self, ax=None, box=True, points=None):
        """:func:`reduced_models.plotting.plot_chart` of this chart."""
        from .plotting import plot_chart

        return plot_chart(self, ax=ax, box=box, points=points)


def chart(model: LinearModel, nus, gammas, label_gamma: float | None = None,
          method: str = DEFAULT_METHOD, **engine) -> ChartResult:
    """Stability chart over the grid ``gammas x nus`` (one batched Floquet run)."""
    engine = engine_options(method, engine, "chart")
    nus = np.asarray(nus, dtype=float)
    gammas = np.asarray(gammas, dtype=float)
    if nus.ndim != 1 or gammas.ndim != 1 or len(nus) < 2 or len(gammas) < 2:
        raise InputError("chart: nu and gamma must be 1-D grids of at least 2 points each "
                         "(for one point use floquet)")
    if np.any(np.diff(nus) <= 0) or np.any(np.diff(gammas) <= 0):
        raise InputError("chart: nu and gamma grids must be strictly increasing (A < B)")
    # results of the sweep: 2n multipliers (complex) and four numbers per point
    check_memory(len(nus) * len(gammas) * (32 * model.n_dof + 40),
                 f"chart: {len(nus)} x {len(gammas)} points of a {model.n_dof}-dof model")
    G, N = np.meshgrid(gammas, nus, indexing="ij")
    res = floquet_sweep(model, N.ravel(), G.ravel(), label=f"chart {model.name}", method=method,
                        **engine)
    shape = G.shape
    c = model.case
    out = ChartResult(
        case=c.name, model=model.name, nu=nus, gamma=gammas,
        spectral_radius=res.spectral_radius.reshape(shape),
        growth_per_revolution=res.growth_per_revolution().reshape(shape),
        error_estimate=res.error_estimate, liouville_max=float(res.liouville_error.max()),
        steps_max=int(res.steps.max()), nu_box=float(c.nu_max), gamma_box=float(c.gamma_max),
        rpm_per_nu=float(c.rpm(1.0)), torque_per_gamma=float(c.torque(1.0)),
        point_error=None if res.point_error is None else res.point_error.reshape(shape),
    )
    # labels on the row nearest label_gamma (default: the top row with unstable points)
    row = _label_row(out, label_gamma)
    if row is not None:
        for lo, hi in _runs(out.unstable[row], nus):
            info = label_interval(model, lo, hi, gammas[row])
            out.labels.append((info["label"], 0.5 * (lo + hi), float(gammas[row])))
            out.label_zones.append(info)
        # a flutter region above the parametric zones (e.g. a bending pair under torque)
        top = int(np.nonzero(out.unstable.any(axis=1))[0][-1])
        if top != row and label_gamma is None:
            at = max(row + 1, int(0.75 * top))  # inside the region, clear of the top axis
            for lo, hi in _runs(out.unstable[top], nus):
                if growth_margin(model, 0.5 * (lo + hi), gammas[top]) > 0:
                    out.labels.append(("flutter", 0.5 * (lo + hi), float(gammas[at])))
                    out.label_zones.append({"kind": "flutter", "modes": [], "order": 0})
    return out


def _label_row(ch: ChartResult, label_gamma):
    """The row at label_gamma, else the highest row with the most separate unstable runs
    (zones are widest there but not yet merged)."""
    if label_gamma is not None:
        return int(np.argmin(np.abs(ch.gamma - label_gamma)))
    counts = [len(_runs(row, ch.nu)) for row in ch.unstable]
    if max(counts) == 0:
        return None
    best = max(counts)
    return int(max(i for i, c in enumerate(counts) if c == best))


def _run_bounds(mask):
    """(start, stop) indices of the runs of True in a 1-D mask (stop exclusive)."""
    idx = np.nonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))[0]
    return list(zip(idx[::2], idx[1::2]))


def _runs(mask, nus):
    """(nu_lo, nu_hi) of the runs of True in mask (grid resolution)."""
    return [(float(nus[a]), float(nus[b - 1])) for a, b in _run_bounds(mask)]


# ---------------------------------------------------------------------------------------
def emanation_points(nu_n, max_order=4):
    """Emanation points of eqs 39-40: (nu, kind, modes, order)."""
    out = []
    m = len(nu_n)
    for i in range(m):
        for j in range(1, max_order + 1):
            out.append((nu_n[i] / j, "principal", (i + 1,), j))
    for i in range(m):
        for k in range(i + 1, m):
            for o in range(1, max_order + 1):
                out.append(((nu_n[i] + nu_n[k]) / (2 * o), "sum", (i + 1, k + 1), o))
                out.append(((nu_n[k] - nu_n[i]) / (2 * o), "difference", (i + 1, k + 1), o))
    return out


def label_interval(model: LinearModel, lo: float, hi: float, gamma: float) -> dict:
    """Classify the unstable interval [lo, hi] at ``gamma`` (see module docstring)."""
    centre = 0.5 * (lo + hi)
    nu_n = natural_frequencies(model, centre).nu_n
    inside = [c for c in emanation_points(nu_n) if lo <= c[0] <= hi]
    if growth_margin(model, centre, gamma) > 0:
        nu_c, kind, modes, order = centre, "flutter", (), 0
    elif inside:
        nu_c, kind, modes, order = min(inside, key=lambda c: (c[3], abs(c[0] - centre)))
    else:
        nu_c, kind, modes, order = min(emanation_points(nu_n), key=lambda c: abs(c[0] - centre))
    if kind == "principal":
        text = f"nu{modes[0]}/{order}"
    elif kind == "flutter":
        text = "flutter"
    else:
        sign = "+" if kind == "sum" else "-"
        text = f"(nu{modes[1]}{sign}nu{modes[0]})/{2 * order}" if kind == "difference" else \
            f"(nu{modes[0]}{sign}nu{modes[1]})/{2 * order}"
    # the other emanation points of the same order inside (e.g. nu3/1 and nu4/1 when the two
    # zones overlap), so that whoever names zones can name them together
    coincident = [] if kind == "flutter" else [[c[1], list(c[2]), c[3]] for c in inside
                                               if c[3] == order]
    return {"label": text, "kind": kind, "modes": list(modes), "order": order,
            "emanation_nu": float(nu_c), "coincident": coincident}


def zones(model: LinearModel, gamma: float, nu_lo: float, nu_hi: float, n_scan: int = 2001,
          xtol: float = 1e-7, method: str = DEFAULT_METHOD, **engine) -> ZonesResult:
    """Unstable intervals in [nu_lo, nu_hi] at ``gamma``, edges refined by root finding.

    Intervals narrower than the scan step ``(nu_hi - nu_lo) / (n_scan - 1)`` may be missed.
    """
    engine = engine_options(method, engine, "zones")
    check_nu([nu_lo, nu_hi], "nu range")
    if not nu_lo < nu_hi:
        raise InputError(f"nu range must satisfy A < B, got {nu_lo!r}:{nu_hi!r}")
    if not (isinstance(n_scan, (int, np.integer)) and n_scan >= 3):
        raise InputError(f"n_scan must be an integer >= 3, got {n_scan!r}")
    if not (np.isfinite(gamma) and gamma >= 0):
        raise InputError(f"gamma must be finite and >= 0, got {gamma!r}")
    nus = np.linspace(nu_lo, nu_hi, n_scan)
    scan = floquet_sweep(model, nus, gamma, label=f"zones {model.name}", method=method, **engine)
    tols = np.broadcast_to(point_tolerance(scan), nus.shape)
    excess = scan.spectral_radius - 1.0 - tols

    # the edges need no step check (n_check) where the method has one
    quiet = {**engine, **({"n_check": 0} if "n_check" in options.keywords(
        engine_for(method)) else {})}

    def f(nu, tol):
        return floquet(model, nu, gamma, method, **quiet).spectral_radius[0] - 1.0 - tol

    def multiplier_type(nu):
        s = floquet(model, nu, gamma, method, **quiet).multipliers[0, 0]
        if abs(s.imag) > 1e-3 * abs(s):
            return "complex"
        return "+1" if s.real > 0 else "-1"

    def edge(i0, i1):
        # the threshold of the bracket's unstable end (the scan's own tolerance there); where
        # the stable end's smaller-or-larger tolerance leaves no sign change, the edge is there
        x0, x1 = nus[i0], nus[i1]
        tol = float(tols[i1] if excess[i1] > 0 else tols[i0])
        rho = scan.spectral_radius
        if (rho[i0] - 1.0 - tol) * (rho[i1] - 1.0 - tol) > 0:  # the scan's own values
            return float(x0 if excess[i1] > 0 else x1)
        try:
            return brentq(f, x0, x1, args=(tol,), xtol=xtol)
        except (RuntimeError, ValueError) as exc:
            raise SolverError(f"zones: the zone edge between nu = {x0:.6g} and {x1:.6g} was "
                              f"not found ({exc}); use a finer --scan") from None

    intervals = []
    for a, b in _run_bounds(excess > 0):
        lo = nu_lo if a == 0 else edge(a - 1, a)
        hi = nu_hi if b == len(nus) else edge(b - 1, b)
        info = label_interval(model, lo, hi, gamma)
        intervals.append(ZoneInterval(
            label=info["label"], kind=info["kind"], modes=_tuple(info["modes"]),
            order=info["order"], coincident=_tuple(info["coincident"]),
            nu_lo=float(lo), nu_hi=float(hi), width_rpm=float(model.case.rpm(hi - lo)),
            emanation_nu=info["emanation_nu"], crossing=multiplier_type(0.5 * (lo + hi)),
            open_lo=bool(a == 0), open_hi=bool(b == len(nus))))
    return ZonesResult(case=model.case.name, model=model.name, gamma=float(gamma),
                       nu_range=(float(nu_lo), float(nu_hi)),
                       scan_step=float(nus[1] - nus[0]), intervals=intervals)
