"""Growth per mode pair from multibody time responses (``exudyn-beam``).

One fit of the total bearing-end response would hide a bending pair starting at 1e-8 m
behind the decaying bearing mode. So the recorded lateral
displacements of every beam node are projected on the at-rest lateral modes, and each pair
(the x-plane and y-plane modes of one order: the bearing pair, the first bending pair, ...)
gets its own growth rate.

1. :func:`lateral_modes`: the at-rest modes of Exudyn's ``ComputeODE2Eigenvalues`` (as
   :mod:`.frequencies`, same classification), as lateral node displacements u, v (global x,
   y) scaled to a largest node displacement of 1 m, with nu_n, kind and order (0 = bearing
   pair, 1 = first bending pair, ...; with a pinned end, ``end="pinned"`` or
   ``"cross"``, there is no bearing pair and the orders start at 1).
2. ``simulate(..., record_nodes=True)`` records node positions and velocities at the output
   rate; :meth:`LateralModes.kick` makes an initial-velocity increment that starts chosen
   modes with chosen displacement amplitudes (``simulate(..., initial_velocity=...)``).
3. :func:`modal_coordinates`: mass-weighted least squares (rho A times the node's share
   of the length) of the node displacements (and velocities) on the modes below ``nu_max``.
   The modes are orthogonal in the full mass matrix (rotary inertia, cross-piece), not in
   the lumped translational one, so the projection is a least-squares fit, not a dot product.
4. :func:`pair_growth` / :func:`run_growth`: per pair, the coordinates filtered to the
   pair's own frequency band (:func:`pair_band`: this removes the other pairs' leakage, see
   below), the modal energy
   ``E = sum_j m_j (qdot_j^2 + omega_j^2 q_j^2) / 2`` (an envelope without the oscillation,
   so the sampling need not resolve the modes), and a straight-line fit of ``log E / 2``
   against time over a window after the torque ramp: rate (1/s), rate per driving
   revolution (``rate * 2 pi / Omega``), the fit's R^2, the window, the amplitudes
   ``sqrt(sum_j q_j^2 + qdot_j^2 / omega_j^2)`` (m) and ``roundoff``: True when the pair's
   amplitude never rose above ``floor`` (default 1e-11 m: the beam's Newton residual floor
   of 1e-7 N allows about 1e-12 m, tests/test_multibody.py).

The at-rest shapes are not the modes of the loaded, spinning shaft: under torque each mode
takes a little of its neighbours' shapes, which the projection shows as small content of
the neighbours at the mode's own frequency. A pair whose coordinate is dominated by such
leakage from a larger pair fits poorly (low R^2); start every pair well above the leakage
(:meth:`LateralModes.kick`).

Sampling: the band filter cannot undo aliasing. Lateral modes above the basis (nu_max)
that the step resolves alias into the lower bands when the output rate is too slow for
them; sample every integration step (``samples_per_rev = steps_per_rev``). Measured at
nu = 0.02, Gamma = 0.0008, 2x the default step: one sample per default step gave the
bearing pair +0.32 /s (R^2 0.55), every step -0.0001 /s, the bending pairs unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ujoint.errors import InputError

from .frequencies import at_rest_eigen
from .model import PINNED_ENDS, ExudynModel

LATERAL = ("x-plane", "y-plane")
DEFAULT_NU_MAX = 20.0  # lab, 16 elements: the bearing pair and four bending pairs
DEFAULT_FLOOR = 1e-11  # m


def pair_label(order: int) -> str:
    return "bearing" if order == 0 else f"bending {order}"


@dataclass(frozen=True)
class LateralModes:
    """At-rest lateral modes of a beam model (columns ascending in frequency).

    ``u``, ``v``: (modes, nodes) global x, y displacement of every node, scaled so that
    the largest node displacement is 1 m (a modal coordinate is then a displacement in m);
    ``vectors``: (ODE2, modes) the full eigenvectors, same scaling; ``weights``: (nodes,)
    rho A times the node's share of the length (kg); ``modal_mass``: sum of
    ``weights (u^2 + v^2)`` per mode (kg); ``order``: 0 for the bearing (rigid-like) pair,
    k for the k-th bending pair, counted per plane (no order 0 with a pinned end)."""

    nu_n: np.ndarray
    omega: np.ndarray
    kind: tuple
    order: np.ndarray
    u: np.ndarray
    v: np.ndarray
    z: np.ndarray
    weights: np.ndarray
    modal_mass: np.ndarray
    vectors: np.ndarray
    omega0: float

    @property
    def pairs(self) -> list[int]:
        return sorted(set(int(k) for k in self.order))

    def pair(self, order: int) -> np.ndarray:
        """Indices of the modes of pair ``order`` (x-plane and y-plane)."""
        idx = np.flatnonzero(self.order == order)
        if idx.size == 0:
            raise InputError(f"no lateral mode pair of order {order!r} below the basis limit"
                             f" (orders {self.pairs})")
        return idx

    def kick(self, amplitudes: dict) -> np.ndarray:
        """ODE2 initial-velocity increment starting each listed mode at the given displacement
        amplitude (m): ``{mode index: amplitude}`` or ``{("pair", order): amplitude}`` for both
        modes of a pair; a velocity ``omega_j a_j phi_j``, consistent with the constraints to
        first order (the eigenvectors lie in their null space)."""
        dv = np.zeros(self.vectors.shape[0])
        for key, a in amplitudes.items():
            idx = self.pair(key[1]) if isinstance(key, tuple) else [int(key)]
            for j in idx:
                dv += float(a) * self.omega[j] * self.vectors[:, j]
        return dv


def lateral_modes(model: ExudynModel, nu_max: float = DEFAULT_NU_MAX) -> LateralModes:
    """The at-rest lateral modes of ``model`` (``exudyn-beam``) with nu_n <= ``nu_max``."""
    if model.shaft != "beam":
        raise InputError(f"lateral_modes needs the beam's nodes: exudyn-beam, not {model.name}")
    if not (math.isfinite(nu_max) and nu_max > 0):
        raise InputError(f"nu_max must be finite and > 0, got {nu_max!r}")
    c = model.case
    built, ev, vec, kinds = at_rest_eigen(model)
    omega = np.sqrt(np.abs(ev))
    keep = [i for i in range(len(ev)) if kinds[i] in LATERAL and omega[i] / c.omega0 <= nu_max]
    idx = np.array([built.mbs.GetNodeODE2Index(n) for n in built.nodes])
    n_el = len(built.nodes) - 1
    weights = np.full(n_el + 1, c.mass_per_length * c.length / n_el)
    weights[[0, -1]] *= 0.5
    z = np.linspace(0.0, c.length, n_el + 1)
    # order 0 is the bearing (rigid-like) pair; a pinned end at z = l (bearing "pinned" or
    # "cross") has none, so there the first bending pair is still order 1
    first = 1 if getattr(model, "end", "bearing") in PINNED_ENDS else 0
    us, vs, vecs, order, count = [], [], [], [], {k: first for k in LATERAL}
    for i in keep:
        phi = vec[:, i]
        u, v = phi[idx], phi[idx + 1]
        amp = np.hypot(u, v)
        k = int(np.argmax(amp))
        scale = (1.0 if (u[k] if abs(u[k]) >= abs(v[k]) else v[k]) >= 0 else -1.0) / amp[k]
        us.append(scale * u)
        vs.append(scale * v)
        vecs.append(scale * phi)
        order.append(count[kinds[i]])
        count[kinds[i]] += 1
    u, v = np.array(us), np.array(vs)
    return LateralModes(nu_n=omega[keep] / c.omega0, omega=omega[keep],
                        kind=tuple(kinds[i] for i in keep), order=np.array(order), u=u, v=v,
                        z=z, weights=weights, modal_mass=(u**2 + v**2) @ weights,
                        vectors=np.array(vecs).T, omega0=c.omega0)


def modal_coordinates(modes: LateralModes, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(modes, samples) coordinates of node displacements ``u``, ``v`` (nodes, samples):
    the least-squares fit weighted by the nodes' masses. Works for velocities alike."""
    u, v = np.atleast_2d(u), np.atleast_2d(v)
    if u.shape != v.shape or u.shape[0] != modes.u.shape[1]:
        raise InputError(f"node arrays must be (nodes = {modes.u.shape[1]}, samples), got "
                         f"{u.shape} and {v.shape}")
    sw = np.sqrt(np.concatenate([modes.weights, modes.weights]))
    phi = np.hstack([modes.u, modes.v]).T * sw[:, None]  # (2 nodes, modes)
    d = np.vstack([u, v]) * sw[:, None]
    q, *_ = np.linalg.lstsq(phi, d, rcond=None)
    return q


@dataclass(frozen=True)
class PairGrowth:
    """Growth of one mode pair over ``window_s`` (s): ``rate_per_s`` (1/s, > 0 grows),
    ``rate_per_rev`` (log growth per driving revolution), ``r2`` of the straight-line fit of
    ``log E / 2``, amplitudes (m) at the window's start and end and its peak, and
    ``roundoff`` (the amplitude never left round-off: the rate means nothing);
    ``band`` (rad/s): the pass band the coordinates were filtered to (None: unfiltered)."""

    order: int
    label: str
    nu_n: tuple
    rate_per_s: float
    rate_per_rev: float
    r2: float
    window_s: tuple
    amplitude_start: float
    amplitude_end: float
    amplitude_peak: float
    roundoff: bool
    band: tuple | None = None

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def pair_band(modes: LateralModes, order: int) -> tuple:
    """Pass band (rad/s) of pair ``order``: from the geometric mean of its lowest frequency
    and the pair below's highest (0 for the bearing pair) to the geometric mean of its
    highest and the pair above's lowest (twice its highest for the last pair)."""
    own = modes.omega[modes.pair(order)]
    below = modes.omega[modes.order == order - 1]
    above = modes.omega[modes.order == order + 1]
    lo = math.sqrt(below.max() * own.min()) if below.size else 0.0
    hi = math.sqrt(own.max() * above.min()) if above.size else 2.0 * own.max()
    return lo, hi


def _band_filter(x, dt, band):
    """Zero-phase Butterworth (order 4, run forward and back) to ``band`` (rad/s)."""
    from scipy.signal import butter, sosfiltfilt

    nyq = math.pi / dt
    lo, hi = band[0] / nyq, band[1] / nyq
    if lo > 0.0:
        sos = butter(4, [lo, hi], btype="bandpass", output="sos")
    else:
        sos = butter(4, hi, btype="lowpass", output="sos")
    return sosfiltfilt(sos, x, axis=-1)


def pair_growth(modes: LateralModes, t, q, qd, window, Omega: float | None = None,
                floor: float = DEFAULT_FLOOR, orders=None, filter: bool = True) -> dict:
    """Growth per pair (``{order: PairGrowth}``) from modal coordinates ``q`` and rates
    ``qd`` (modes, samples) at times ``t`` (s), fitted over ``window = (t0, t1)``.
    ``Omega``: the driving speed (rad/s) for the rate per revolution (nan without).

    ``filter`` (default): before the envelope, each pair's coordinates are filtered to its
    own band (:func:`pair_band`), which removes what the other pairs leak into them through
    the difference between the at-rest and the loaded shapes. The leak matters because the
    envelope divides the rate by the pair's own frequency: a leak at the first bending
    frequency into the bearing coordinates is magnified 20x. Needs uniform sampling fast
    enough for the band (Nyquist 1.25x its upper edge; the window loses 4 periods of the
    band's lower edge, or of the low-pass cutoff, at its end for the filter's transient);
    a pair whose band the sampling cannot hold is fitted unfiltered (``band=None``)."""
    t = np.asarray(t, dtype=float)
    t0, t1 = (float(x) for x in window)
    dt = np.diff(t)
    uniform = t.size > 8 and np.allclose(dt, dt.mean(), rtol=1e-6, atol=1e-12)
    out = {}
    for k in (modes.pairs if orders is None else orders):
        idx = modes.pair(k)
        band = pair_band(modes, k) if filter else None
        qk, qdk, t1k = q[idx], qd[idx], t1
        if band is not None and uniform and math.pi / dt.mean() > 1.25 * band[1]:
            qk, qdk = _band_filter(qk, dt.mean(), band), _band_filter(qdk, dt.mean(), band)
            edge = 4.0 * 2.0 * math.pi / (band[0] if band[0] > 0 else band[1])
            t1k = min(t1, t[-1] - edge)
        else:
            band = None
        sel = (t >= t0) & (t <= t1k)
        if np.count_nonzero(sel) < 3:
            raise InputError(f"the fit window ({t0:.4g}, {t1k:.4g}) s holds "
                             f"{np.count_nonzero(sel)} samples (run {t[0]:.4g}..{t[-1]:.4g} s);"
                             f" need 3 or more")
        w = modes.omega[idx][:, None]
        m = modes.modal_mass[idx][:, None]
        q_, qd_ = qk, qdk
        amp = np.sqrt(np.sum(q_**2 + (qd_ / w) ** 2, axis=0))
        energy = 0.5 * np.sum(m * (qd_**2 + (w * q_) ** 2), axis=0)
        ts, y = t[sel], 0.5 * np.log(np.maximum(energy[sel], 1e-300))
        slope, icpt = np.polyfit(ts, y, 1)
        res = y - (slope * ts + icpt)
        ss = float(np.sum((y - y.mean()) ** 2))
        r2 = 1.0 - float(np.sum(res**2)) / ss if ss > 0 else float("nan")
        a = amp[sel]
        out[k] = PairGrowth(order=k, label=pair_label(k), nu_n=tuple(float(x) for x in modes.nu_n[idx]),
                            rate_per_s=float(slope),
                            rate_per_rev=float(slope * 2.0 * math.pi / Omega) if Omega else math.nan,
                            r2=r2, window_s=(float(ts[0]), float(ts[-1])),
                            amplitude_start=float(a[0]), amplitude_end=float(a[-1]),
                            amplitude_peak=float(a.max()), roundoff=bool(a.max() < floor),
                            band=band)
    return out


def modal_response(modes: LateralModes, result):
    """``(t, q, qd)`` of a run recorded with ``record_nodes=True``: time (s) and the modal
    coordinates (m) and rates (m/s), (modes, samples)."""
    o = result.outputs
    if "nodes_u" not in o:
        raise InputError("the run has no node histories: simulate(..., record_nodes=True)")
    if o["nodes_u"].shape[0] != modes.u.shape[1]:
        raise InputError(f"the run has {o['nodes_u'].shape[0]} nodes, the modes "
                         f"{modes.u.shape[1]}: use the modes of the same model")
    Omega = result.nu * modes.omega0
    return (result.tau / Omega, modal_coordinates(modes, o["nodes_u"], o["nodes_v"]),
            modal_coordinates(modes, o["nodes_du"], o["nodes_dv"]))


def run_growth(modes: LateralModes, result, model: ExudynModel | None = None, window=None,
               settle: float = 0.5, floor: float = DEFAULT_FLOOR, orders=None,
               filter: bool = True) -> dict:
    """Growth per pair of a recorded run. ``window`` (s): default from ``settle`` seconds
    after the end of the model's torque ramp (``model`` needed for it) to the run's end."""
    t, q, qd = modal_response(modes, result)
    Omega = result.nu * modes.omega0
    if window is None:
        if model is None:
            raise InputError("run_growth needs the model (its torque ramp) or a window")
        window = (model._ramp_time(Omega) + settle, t[-1])
    return pair_growth(modes, t, q, qd, window, Omega=Omega, floor=floor, orders=orders,
                       filter=filter)


def pair_period_map(modes: LateralModes, result, model: ExudynModel, order: int = 0,
                    settle: float = 0.5) -> dict:
    """Floquet multipliers of pair ``order`` identified from a run: the pair's modal
    coordinates and rates, filtered to the pair's band, sampled once per coefficient period
    (half a driving revolution, ``pi / Omega``) after the ramp, and the one-period map
    ``z_{k+1} = A z_k`` fitted by least squares (the method of :mod:`comparisons.growth`
    applied to modal coordinates instead of bearing-end displacements). Its eigenvalues are
    the pair's multipliers: ``{"multipliers", "rate_per_s" (the largest), "residual",
    "periods"}``. Needs the period sampled on the output grid (every step sampled)."""
    t, q, qd = modal_response(modes, result)
    Omega = result.nu * modes.omega0
    idx = modes.pair(order)
    band = pair_band(modes, order)
    dt = float(np.mean(np.diff(t)))
    z = np.vstack([q[idx], qd[idx] / modes.omega[idx][:, None]])
    t_end = t[-1]
    if math.pi / dt > 1.25 * band[1]:
        z = _band_filter(z, dt, band)
        t_end -= 4.0 * 2.0 * math.pi / (band[0] if band[0] > 0 else band[1])
    period = math.pi / Omega
    t0 = model._ramp_time(Omega) + settle
    samples = np.arange(t0, t_end, period)
    if len(samples) < 3 * z.shape[0]:
        raise InputError(f"pair_period_map: {len(samples)} periods in the window; need at "
                         f"least {3 * z.shape[0]}")
    Z = np.array([np.interp(samples, t, row) for row in z])
    Z = Z / np.maximum(np.std(Z, axis=1, keepdims=True), 1e-300)
    X, Y = Z[:, :-1], Z[:, 1:]
    A = np.linalg.lstsq(X.T, Y.T, rcond=1e-10)[0].T
    res = float(np.linalg.norm(Y - A @ X) / np.linalg.norm(Y))
    mult = np.linalg.eigvals(A)
    mult = mult[np.argsort(-np.abs(mult))]
    rates = np.log(np.abs(mult)) / period
    return {"multipliers": mult, "rates_per_s": rates, "rate_per_s": float(rates[0]),
            "residual": res, "periods": int(len(samples))}
