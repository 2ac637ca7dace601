"""Monodromy engine whose cost does not grow with the highest mode: periodic block
decoupling in the at-rest modal coordinates, then exact small-block integration.

For every point of a :class:`floquet.HillSystem`:

1. **Modal form.** ``A(tau) = [[0, I], [-K(tau), -C(tau)]]`` is written in the eigenbasis of
   its period mean ``A0`` (mean stiffness, damping and gyroscopic terms):
   ``A_hat(tau) = Lambda + B(tau)``, Lambda diagonal (propagated exactly), B the periodic
   part (the 2 tau harmonics, p1, p2), sampled at ``n_samples`` equidistant times.
2. **Clusters.** States i, j whose coupling can be resonant, ``|2 i m - (l_i - l_j)| <
   max|B_ij| / eps`` for some harmonic ``|m| <= 3``, are put in one cluster (transitively).
   The low modes form one cluster, each stiff bending pair forms two (its +/- frequency
   halves), and at high speed everything is one cluster (then nothing is stiff).
3. **Decoupling.** A periodic near-identity change of variables ``x = (I + P(tau)) y``
   (period pi, so the multipliers do not change) removes the coupling between clusters:
   ``P' - [Lambda, P] = A_ob`` is solved exactly harmonic by harmonic (FFT), and
   ``A <- (I + P)^-1 (A (I + P) - P')`` is evaluated exactly at the samples; repeated until
   the neglected inter-cluster coupling R changes the exponents by less than the tolerance
   (second order: ``sum_j |R_ij| |R_ji| / |divisor_ij|``). Each pass shrinks R by
   ``coupling / gap``, so stiffer modes converge *faster*.
4. **Blocks.** Each cluster's diagonal block of the decoupled system is integrated over one
   period in a frame rotating with the cluster's mean frequency (an exact factor
   ``exp(i theta pi)`` on its multipliers), with fixed-step DOP853 (order 8) whose step
   resolves only the cluster's own slow dynamics (``h w <= h_omega``). The coefficients
   between samples come from their trigonometric interpolant (spectrally accurate; the top
   harmonics are checked).

Error estimate: the decoupling bound above, the size of the top harmonics, and a
Richardson estimate of the block integration (a sample rerun with 4/5 of the steps), all
in units of the spectral radius. Liouville's formula is checked on the product of the
block determinants. The cost is estimated up front (block steps per period) and a point
that would exceed ``max_steps`` is named before any integration.
"""

from __future__ import annotations

import numpy as np

from ujoint.errors import InputError, SolverError

from .floquet import FloquetResult, HillSystem, sorted_checked

from ._tableau import A as _A
from ._tableau import B as _B
from ._tableau import C as _C
from ._tableau import N_STAGES as _NS
ORDER = 8
EPS_GAP = 0.05  # largest coupling / divisor allowed between clusters
MAX_PASSES = 12
CHUNK_BYTES = 24e6  # one (points, samples, 2n, 2n) complex array per chunk


def _modal(sys: HillSystem, ns: int):
    """Eigen-decomposition of the mean and the modal periodic part at ns samples."""
    n, P = sys.n_dof, sys.n_points
    s = np.arange(ns) * (sys.period / ns)
    fk = np.asarray(sys.fK(s), float).reshape(sys.K.shape[0], ns)
    fc = np.asarray(sys.fC(s), float).reshape(sys.C.shape[0], ns)
    mk, mc = fk.mean(axis=1), fc.mean(axis=1)
    Kbar = np.einsum("k,kpij->pij", mk, sys.K)
    Cbar = np.einsum("k,kpij->pij", mc, sys.C)
    A0 = np.zeros((P, 2 * n, 2 * n))
    A0[:, :n, n:] = np.eye(n)
    A0[:, n:, :n] = -Kbar
    A0[:, n:, n:] = -Cbar
    lam, V = np.linalg.eig(A0)
    # order states by frequency (then decay) so that clusters are mostly contiguous
    order = np.argsort(lam.imag + 1e-9 * lam.real, axis=1)
    lam = np.take_along_axis(lam, order, axis=1)
    V = np.take_along_axis(V, order[:, None, :], axis=2)
    Vi = np.linalg.inv(V)
    Vb = Vi[:, :, n:]  # (P, 2n, n)
    A = np.zeros((P, ns, 2 * n, 2 * n), complex)
    for k in range(sys.K.shape[0]):
        d = fk[k] - mk[k]
        if np.max(np.abs(d)) == 0:
            continue
        Bk = -Vb @ (sys.K[k] @ V[:, :n, :])
        A += d[None, :, None, None] * Bk[:, None]
    for k in range(sys.C.shape[0]):
        d = fc[k] - mc[k]
        if np.max(np.abs(d)) == 0:
            continue
        Bk = -Vb @ (sys.C[k] @ V[:, n:, :])
        A += d[None, :, None, None] * Bk[:, None]
    idx = np.arange(2 * n)
    A[:, :, idx, idx] += lam[:, None, :]
    return lam, V, Vi, A


def _clusters(lam, A, eps=EPS_GAP, mh=3):
    """Cluster label of every state (P, 2n): the smallest state index of its component."""
    P, m2 = lam.shape
    dev = A - np.diagonal(A, axis1=2, axis2=3).mean(axis=1)[:, None, :, None] * np.eye(m2)
    c = np.max(np.abs(dev), axis=1)
    c = np.maximum(c, c.transpose(0, 2, 1))
    d = lam[:, :, None] - lam[:, None, :]
    harm = np.arange(-mh, mh + 1)
    div = np.min(np.abs(2j * harm[None, None, None, :] - d[..., None]), axis=-1)
    adj = (div * eps < c) | np.eye(m2, dtype=bool)[None]
    reach = adj.astype(np.float64)
    for _ in range(int(np.ceil(np.log2(m2))) + 1):
        reach = np.minimum(reach @ reach, 1.0)
    reach = reach > 0
    return np.argmax(reach, axis=2)  # first state of the component


def _harmonics(ns):
    return np.fft.fftfreq(ns, 1.0 / ns).astype(int)


def _decouple(lam, A, labels, tol_exp, max_passes=MAX_PASSES):
    """Block-diagonalize A (P, ns, 2n, 2n) between clusters; returns (A, T0, err, passes).

    T0 = T(0), the accumulated transformation at tau = 0 (the samples start at 0)."""
    P, ns, m2, _ = A.shape
    ob = labels[:, :, None] != labels[:, None, :]  # (P, 2n, 2n)
    m = _harmonics(ns)
    nyq = np.abs(m) == ns // 2
    T0 = np.broadcast_to(np.eye(m2, dtype=complex), (P, m2, m2)).copy()
    eye = np.eye(m2)
    err = np.zeros(P)
    passes = 0
    active = np.ones(P, dtype=bool)
    for it in range(max_passes + 1):
        Lk = np.diagonal(A, axis1=2, axis2=3).mean(axis=1)  # (P, 2n)
        R = np.where(ob[:, None], A, 0.0)
        Rh = np.fft.fft(R, axis=1) / ns  # (P, m, 2n, 2n)
        divs = 2j * m[None, :, None, None] - (Lk[:, None, :, None] - Lk[:, None, None, :])
        Rmax = np.max(np.abs(Rh), axis=1)
        dmin = np.min(np.abs(divs), axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.where(ob, Rmax * Rmax.transpose(0, 2, 1) / dmin, 0.0).sum(axis=2).max(axis=1)
        err = np.nan_to_num(e, nan=np.inf)
        active = err > tol_exp
        if not np.any(active) or it == max_passes:
            break
        passes += 1
        ia = np.nonzero(active)[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            Ph = np.where(ob[ia, None], Rh[ia] / divs[ia], 0.0)
        Ph[:, nyq] = 0.0
        Ph = np.nan_to_num(Ph)
        Pt = np.fft.ifft(Ph, axis=1) * ns
        dPt = np.fft.ifft(Ph * (2j * m)[None, :, None, None], axis=1) * ns
        Aa = A[ia]
        X = Aa + Aa @ Pt - dPt
        IP = Pt + eye
        A[ia] = np.linalg.solve(IP, X)
        T0[ia] = T0[ia] @ IP[:, 0]
    return A, T0, err, passes


def _eval(Dh, m, tau):
    """Trigonometric interpolant sum_m Dh_m exp(2 i m tau) at tau (1-D): (Q, len, s, s)."""
    E = np.exp(2j * np.outer(tau, m))  # (len, ns)
    return np.einsum("tm,qmij->qtij", E, Dh)


def _integrate_blocks(Dh, m, period, steps):
    """DOP853 with `steps` fixed steps of w' = D(tau) w, W(0) = I; Dh (Q, ns, s, s)."""
    Q, ns, s, _ = Dh.shape
    h = period / steps
    W = np.broadcast_to(np.eye(s, dtype=complex), (Q, s, s)).copy()
    k = np.empty((_NS, Q, s, s), complex)
    for j in range(steps):
        Dn = _eval(Dh, m, (j + _C) * h)  # (Q, NS, s, s)
        for st in range(_NS):
            if st == 0:
                Z = W
            else:
                Z = W + h * np.tensordot(_A[st, :st], k[:st], axes=(0, 0))
            k[st] = Dn[:, st] @ Z
        W = W + h * np.tensordot(_B, k, axes=(0, 0))
    return W


def _block_bound(Dh):
    """Frequency bound of each block w' = D w (per unit tau): |eig(mean)| + deviation."""
    mean = Dh[:, 0]
    w = np.max(np.abs(np.linalg.eigvals(mean)), axis=1) if mean.shape[-1] > 0 else 0
    dev = np.sum(np.linalg.norm(Dh[:, 1:], ord=2, axis=(2, 3)), axis=1)
    return w + dev


def estimate_cost(sys: HillSystem, h_omega: float = 0.35, n_samples: int = 16):
    """Block steps per period each point will need (no integration)."""
    lam, V, Vi, A = _modal(sys, n_samples)
    labels = _clusters(lam, A)
    out = np.zeros(sys.n_points)
    for p in range(sys.n_points):
        for lab in np.unique(labels[p]):
            idx = np.nonzero(labels[p] == lab)[0]
            theta = float(np.mean(lam[p, idx].imag))
            blk = A[p][:, idx][:, :, idx] - 1j * theta * np.eye(len(idx))
            Dh = np.fft.fft(blk, axis=0)[None] / n_samples
            out[p] = max(out[p], sys.period * _block_bound(Dh)[0] / h_omega)
    return out


_KERNEL_FAILED = False


def _blocks(Dflat, off, size, steps, m, period):
    """Integrate all blocks (flat layout); compiled when numba is available."""
    global _KERNEL_FAILED
    import os
    if not _KERNEL_FAILED and os.environ.get("UJOINT_FLOQUET", "").lower() != "numpy":
        try:
            from ._decoupled_kernel import blocks_kernel
            return blocks_kernel(Dflat, off, size, steps.astype(np.int64), m.astype(np.float64),
                                 float(period), _A, _B, _C)
        except ImportError:
            pass
        except Exception as exc:  # a compiler problem must not stop the analysis
            import warnings
            _KERNEL_FAILED = True
            warnings.warn(f"compiled block kernel unavailable ({exc}); using numpy", RuntimeWarning)
    ns = len(m)
    out = []
    for b in range(len(size)):
        sz = size[b]
        Dh = Dflat[off[b]:off[b] + ns * sz * sz].reshape(1, ns, sz, sz)
        out.append(_integrate_blocks(Dh, m, period, int(steps[b]))[0].ravel())
    return np.concatenate(out) if out else np.zeros(0, complex)


def _run_chunk(sys, lam, V, A, labels, tol, h_omega, min_steps, max_steps, n_check,
               keep_matrices):
    """All points of one chunk: decouple, then integrate every (point, cluster) block."""
    P, ns, m2, _ = A.shape
    T = sys.period
    m = _harmonics(ns)
    # exponent tolerance: d rho = rho T d mu; keep the decoupling well below tol
    A, T0, dec_err, passes = _decouple(lam, A, labels, tol_exp=0.05 * tol / T)
    Ah = np.fft.fft(A, axis=1) / ns
    top = np.abs(m) >= ns // 2 - 1
    tail = np.max(np.abs(Ah[:, top]), axis=(1, 2, 3)) * T
    # flat list of blocks
    pts, idxs, thetas, Dparts, need = [], [], [], [], []
    for p in range(P):
        for g in np.unique(labels[p]):
            idx = np.nonzero(labels[p] == g)[0]
            th = float(np.mean(lam[p, idx].imag))
            Dh = Ah[p][:, idx][:, :, idx].copy()
            Dh[0] -= 1j * th * np.eye(len(idx))
            pts.append(p)
            idxs.append(idx)
            thetas.append(th)
            Dparts.append(Dh)
    size = np.array([len(i) for i in idxs], dtype=np.int64)
    # cost up front: steps per block from its frequency bound
    for s_ in np.unique(size):
        sel = np.nonzero(size == s_)[0]
        Dh = np.stack([Dparts[i] for i in sel])
        w = _block_bound(Dh)
        need.append((sel, np.maximum(T * w / h_omega, min_steps)))
    st = np.empty(len(size))
    for sel, nd in need:
        st[sel] = nd
    bad = ~(st <= max_steps)
    if np.any(bad):
        b = int(np.argmax(bad))
        raise InputError(f"Floquet engine (decoupled): point {pts[b]} of this batch needs "
                         f"{st[b]:.3g} steps per period for a block of {size[b]} states "
                         f"(at most {max_steps}); speed too low against its low modes")
    st = (8 * np.ceil(st / 8)).astype(np.int64)
    off = np.zeros(len(size) + 1, dtype=np.int64)
    off[1:] = np.cumsum(ns * size * size)
    Dflat = np.concatenate([d.ravel() for d in Dparts])
    Wflat = _blocks(Dflat, off, size, st, m, T)
    woff = np.zeros(len(size) + 1, dtype=np.int64)
    woff[1:] = np.cumsum(size * size)
    Ws = [Wflat[woff[b]:woff[b + 1]].reshape(size[b], size[b]) for b in range(len(size))]
    pts = np.array(pts)
    err_int = np.zeros(P)
    if n_check:
        pick = np.unique(np.linspace(0, P - 1, min(n_check, P)).astype(int))
        bs = np.nonzero(np.isin(pts, pick))[0]
        cs = np.array([min(int(8 * np.ceil(0.8 * st[b] / 8)), st[b] - 8) for b in bs], np.int64)
        o2 = np.zeros(len(bs) + 1, dtype=np.int64)
        o2[1:] = np.cumsum(ns * size[bs] * size[bs])
        Wc = _blocks(np.concatenate([Dparts[b].ravel() for b in bs]), o2, size[bs], cs, m, T)
        w2 = np.zeros(len(bs) + 1, dtype=np.int64)
        w2[1:] = np.cumsum(size[bs] ** 2)
        e = 0.0
        for i, b in enumerate(bs):
            Wb = Wc[w2[i]:w2[i + 1]].reshape(size[b], size[b])
            rf = np.max(np.abs(np.linalg.eigvals(Ws[b])))
            rc = np.max(np.abs(np.linalg.eigvals(Wb)))
            e = max(e, abs(rf - rc) / ((st[b] / cs[i]) ** ORDER - 1.0))
        err_int[:] = e
    mult = np.empty((P, m2), complex)
    logdet = np.zeros(P, complex)
    steps_used = np.zeros(P, dtype=int)
    Sd = np.zeros((P, m2, m2), complex) if keep_matrices else None
    for b in range(len(size)):
        p, idx, th = pts[b], idxs[b], thetas[b]
        ph = np.exp(1j * th * T)
        W = Ws[b]
        mult[p, idx] = np.linalg.eigvals(W) * ph
        sign, ld = np.linalg.slogdet(W)
        logdet[p] += ld + np.log(sign) + 1j * th * T * len(idx)
        steps_used[p] = max(steps_used[p], st[b])
        if keep_matrices:
            Sd[p][np.ix_(idx, idx)] = W * ph
    S = None
    if keep_matrices:
        Sm = T0 @ Sd @ np.linalg.inv(T0)
        S = (V @ Sm @ np.linalg.inv(V)).real
    rho = np.max(np.abs(mult), axis=1)
    err = rho * (T * dec_err + tail) + err_int
    return mult, logdet, steps_used, err, S, passes


def monodromy_decoupled(sys: HillSystem, h_omega: float = 0.35, min_steps: int = 16,
                        n_check: int = 16, keep_matrices: bool = False,
                        liouville_tol: float | None = 1e-8, max_steps: int = 50_000,
                        tol: float = 1e-10, n_samples: int = 16) -> FloquetResult:
    """Floquet multipliers of every point of ``sys`` by periodic block decoupling (see the
    module docstring). Same result type as :func:`floquet.monodromy`."""
    if not (0 < h_omega <= 2):
        raise InputError(f"h_omega must lie in (0, 2], got {h_omega!r}")
    if not (isinstance(n_samples, (int, np.integer)) and n_samples >= 8 and n_samples % 2 == 0):
        raise InputError(f"n_samples must be an even integer >= 8, got {n_samples!r}")
    P, n = sys.n_points, sys.n_dof
    m2 = 2 * n
    mult = np.empty((P, m2), complex)
    logdet = np.empty(P, complex)
    steps = np.empty(P, dtype=int)
    err = np.empty(P)
    S = np.empty((P, m2, m2)) if keep_matrices else None
    chunk = max(8, int(CHUNK_BYTES / (n_samples * m2 * m2 * 16)))
    for c0 in range(0, P, chunk):
        part = np.arange(c0, min(P, c0 + chunk))
        sub = sys.take(part)
        ns = n_samples
        lam, V, Vi, A = _modal(sub, ns)
        labels = _clusters(lam, A)
        out = _run_chunk(sub, lam, V, A, labels, tol, h_omega, min_steps, max_steps, n_check,
                         keep_matrices)
        mult[part], logdet[part], steps[part], err[part] = out[:4]
        if keep_matrices:
            S[part] = out[4]
    if not np.all(np.isfinite(mult)):
        bad = int(np.argmax(~np.isfinite(mult).all(axis=1)))
        raise SolverError(f"Floquet engine (decoupled): point {bad} overflowed")
    mult, liou = sorted_checked(mult, logdet, sys, liouville_tol, "Floquet engine (decoupled)")
    return FloquetResult(multipliers=mult, spectral_radius=np.abs(mult[:, 0]), steps=steps,
                         error_estimate=float(np.max(err)), liouville_error=liou,
                         period=sys.period, monodromy=S)
