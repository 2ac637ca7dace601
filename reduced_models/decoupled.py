"""Monodromy engine whose cost does not grow with the highest mode: periodic block
decoupling in the at-rest modal coordinates, then exact small-block integration.

For every point of a :class:`floquet.HillSystem`:

1. **Modal form.** ``A(tau) = [[0, I], [-K(tau), -C(tau)]]`` is written in the eigenbasis of
   its period mean ``A0`` (mean stiffness, damping and gyroscopic terms):
   ``A_hat(tau) = Lambda + B(tau)``, Lambda diagonal (propagated exactly), B the periodic
   part (the 2 tau harmonics, p1, p2), sampled at ``n_samples`` equidistant times.
   The system is real, so its modal states come in conjugate pairs (``_Basis``: the
   upper halves, their conjugates, then the real eigenvalues of overdamped modes). The
   *real* modal basis ``[Re v, Im v]`` differs from the complex one by a constant unitary
   with two entries per row: every dense product below runs in real arithmetic (a
   quarter of the complex work), and a matrix moves to the complex basis, where the
   divisors are diagonal, in O(n^2).
2. **Clusters.** States i, j whose coupling can be resonant, ``|2 i m - (l_i - l_j)| <
   max|B_ij| / eps`` for some harmonic ``|m| <= 3``, are put in one cluster (transitively).
   The low modes form one cluster, each stiff bending pair forms two (its +/- frequency
   halves, conjugate to each other), and at high speed everything is one cluster (then
   nothing is stiff).
3. **Decoupling.** A periodic near-identity change of variables ``x = (I + P(tau)) y``
   (period pi, so the multipliers do not change) removes the coupling between clusters:
   ``P' - [Lambda, P] = A_ob`` is solved exactly harmonic by harmonic (FFT), and
   ``A <- (I + P)^-1 (A (I + P) - P')`` is evaluated exactly at the samples (the inverse
   by elimination, or by its Neumann series once P is so small that a few terms reach
   round-off, as in the later passes); repeated until
   the neglected inter-cluster coupling R changes the exponents by less than the tolerance
   (second order: ``sum_j |R_ij| |R_ji| / |divisor_ij|``). Each pass shrinks R by
   ``coupling / gap``, so stiffer modes converge *faster*; two passes are typical.
4. **Blocks.** Each cluster's diagonal block of the decoupled system is integrated over one
   period in a frame rotating with the cluster's mean frequency (an exact factor
   ``exp(i theta pi)`` on its multipliers), with fixed-step DOP853 (order 8) whose step
   resolves only the cluster's own slow dynamics (``h w <= h_omega``). The coefficients
   between samples come from their trigonometric interpolant (spectrally accurate; the top
   harmonics are checked). A cluster's conjugate has the conjugate monodromy, so only one
   of each pair is integrated; a self-conjugate cluster (the low modes, or everything at
   high speed) has no mean frequency and is integrated in its own real basis, in real
   arithmetic, with the real trigonometric interpolant.

Error estimate: the decoupling bound above, the size of the top harmonics, and a
Richardson estimate of the block integration (``n_check`` points rerun with 4/5 of the
steps), all in units of the spectral radius. Liouville's formula is checked on the product
of the block determinants. The cost is estimated up front (block steps per period) and a
point that would exceed ``max_steps`` is named before any integration.

Compiled: with numba, the clusters, the decoupling passes (one point per iteration of a
parallel loop, everything in cache) and the block integrations run in
:mod:`_decoupled_kernel`; the numpy code here is the reference (``UJOINT_FLOQUET=numpy``)
and the tests check that both agree to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ujoint.errors import InputError, SolverError

from ._tableau import N_STAGES as _NS
from ._tableau import A as _A
from ._tableau import B as _B
from ._tableau import C as _C
from .floquet import FloquetResult, HillSystem, sorted_checked

ORDER = 8
EPS_GAP = 0.05  # largest coupling / divisor allowed between clusters
MAX_PASSES = 12
_KERNEL_FAILED = False  # set once a compiled kernel failed in this process
CHUNK_BYTES = 24e6  # one (points, samples, 2n, 2n) complex array per chunk
NODE_BYTES = 16e6  # block coefficients at the stage nodes, per batch


class _Basis:
    """Index layout of the complex modal basis of real systems: ``k`` conjugate pairs and
    ``r`` real eigenvalues, ordered [upper halves (imag > 0), their conjugates, reals].

    The real modal basis ``Wr = [sqrt2 Re v, sqrt2 Im v, w]`` and the complex one
    ``Vc = Wr U`` differ by a constant unitary ``U`` with two entries per row, so a matrix
    moves between them in O(n^2) (:meth:`to_complex`, :meth:`to_real`). Every dense
    product of the decoupling runs in the real basis (a quarter of the complex work); the
    divisors and the clusters live in the complex one."""

    def __init__(self, k: int, r: int):
        self.k, self.r, self.m2 = k, r, 2 * k + r
        i = np.arange(self.m2)
        self.partner = np.where(i < k, i + k, np.where(i < 2 * k, i - k, i))

    def to_complex(self, X):
        """U^H X U over the last two axes (X real or complex)."""
        k, s = self.k, np.sqrt(0.5)
        a, b, c = X[..., :k, :], X[..., k:2 * k, :], X[..., 2 * k:, :]
        Y = np.concatenate([s * (a - 1j * b), s * (a + 1j * b), c + 0j], axis=-2)
        a, b, c = Y[..., :k], Y[..., k:2 * k], Y[..., 2 * k:]
        return np.concatenate([s * (a + 1j * b), s * (a - 1j * b), c], axis=-1)

    def to_real(self, X, real: bool = True):
        """U X U^H over the last two axes; its real part (``real``: exact for
        conjugate-symmetric X, as a real system's matrices in time are)."""
        k, s = self.k, np.sqrt(0.5)
        u, lo, c = X[..., :k, :], X[..., k:2 * k, :], X[..., 2 * k:, :]
        Z = np.concatenate([s * (u + lo), 1j * s * (u - lo), c], axis=-2)
        u, lo, c = Z[..., :k], Z[..., k:2 * k], Z[..., 2 * k:]
        Y = np.concatenate([s * (u + lo), -1j * s * (u - lo), c], axis=-1)
        return Y.real if real else Y


def _mean_matrix(sys: HillSystem, ns: int):
    """Sample times' coefficient weights and the period-mean first-order matrix A0."""
    n, P = sys.n_dof, sys.n_points
    s = np.arange(ns) * (sys.period / ns)
    fk = np.asarray(sys.fK(s), float).reshape(sys.K.shape[0], ns)
    fc = np.asarray(sys.fC(s), float).reshape(sys.C.shape[0], ns)
    mk, mc = fk.mean(axis=1), fc.mean(axis=1)
    A0 = np.zeros((P, 2 * n, 2 * n))
    A0[:, :n, n:] = np.eye(n)
    A0[:, n:, :n] = -np.einsum("k,kpij->pij", mk, sys.K)
    A0[:, n:, n:] = -np.einsum("k,kpij->pij", mc, sys.C)
    return fk - mk[:, None], fc - mc[:, None], A0


def _modal(sys: HillSystem, ns: int, dk, dc, A0, lam, V, basis: _Basis):
    """The system at ns samples in the real modal basis of its mean: (P, ns, 2n, 2n) real.

    ``lam``, ``V``: eigenvalues and eigenvectors of ``A0`` in the basis's order."""
    n, P = sys.n_dof, sys.n_points
    k = basis.k
    Wr = np.concatenate([np.sqrt(2) * V[:, :, :k].real, np.sqrt(2) * V[:, :, :k].imag,
                         V[:, :, 2 * k:].real], axis=2)
    Wi = np.linalg.inv(Wr)
    Wb = Wi[:, :, n:]  # (P, 2n, n)
    terms, weights = [Wi @ A0 @ Wr], [np.ones(ns)]
    for M, d, rows in ((sys.K, dk, slice(None, n)), (sys.C, dc, slice(n, None))):
        for j in range(M.shape[0]):
            if np.max(np.abs(d[j])) > 0:
                terms.append(-Wb @ (M[j] @ Wr[:, rows, :]))
                weights.append(d[j])
    B = np.stack(terms, axis=1).reshape(P, len(terms), 4 * n * n)
    A = np.matmul(np.stack(weights, axis=1), B).reshape(P, ns, 2 * n, 2 * n)
    return A, Wr, Wi


def _eigen(lam, V):
    """Eigenvalues and eigenvectors of the mean (from ``np.linalg.eig``) in the layout of
    :class:`_Basis`: (k, lam, V), k the number of conjugate pairs, which must be the same
    for every point given (see :func:`_by_pairs`)."""
    up = lam.imag > 0
    re = lam.imag == 0
    k = int(up.sum(axis=1)[0])
    # upper halves by frequency, then their exact conjugates, then the reals by value
    o_up = np.argsort(np.where(up, lam.imag, np.inf), axis=1)[:, :k]
    o_re = np.argsort(np.where(re, lam.real, np.inf), axis=1)[:, :lam.shape[1] - 2 * k]
    lu = np.take_along_axis(lam, o_up, axis=1)
    Vu = np.take_along_axis(V, o_up[:, None, :], axis=2)
    lr = np.take_along_axis(lam, o_re, axis=1).real + 0j
    Vr = np.take_along_axis(V, o_re[:, None, :], axis=2).real + 0j
    return k, np.concatenate([lu, lu.conj(), lr], axis=1), np.concatenate([Vu, Vu.conj(), Vr], axis=2)


def _by_pairs(lam):
    """Index sets of the points with equal numbers of conjugate pairs (the layout of the
    modal basis depends on it; a real eigenvalue is an overdamped mode)."""
    k = np.sum(lam.imag > 0, axis=1)
    return [np.nonzero(k == v)[0] for v in np.unique(k)]


def _labels(lam, A, basis: _Basis):
    """:func:`_clusters` of the system's samples A (real modal basis); compiled when numba
    is available."""
    kernel = _compiled("cluster_kernel")
    out = None if kernel is None else kernel(A, basis.k, lam, EPS_GAP, 3)
    if out is not None:
        return out
    Ac = basis.to_complex(A)
    m2 = A.shape[-1]
    dev = Ac - np.diagonal(Ac, axis1=2, axis2=3).mean(axis=1)[:, None, :, None] * np.eye(m2)
    return _clusters(lam, np.max(np.abs(dev), axis=1))


def _clusters(lam, c, eps=EPS_GAP, mh=3):
    """Cluster label of every state (P, 2n): the smallest state index of its component;
    ``c``: the largest periodic coupling of every pair of states over the samples,
    ``max_t |A_c(t) - diag(mean A_c)|`` (complex basis)."""
    P, m2 = lam.shape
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


def _decouple(lam, A, basis: _Basis, labels, tol_exp, max_passes=MAX_PASSES):
    """Block-diagonalize A (P, ns, 2n, 2n), real modal basis, between clusters; returns
    (A, T0, err) with A and T0 = T(0) (the samples start at 0) in that basis and
    err the neglected coupling's bound on the exponents (per unit tau)."""
    P, ns, m2, _ = A.shape
    ob = labels[:, :, None] != labels[:, None, :]  # (P, 2n, 2n)
    m = _harmonics(ns)
    nyq = np.abs(m) == ns // 2
    T0 = np.broadcast_to(np.eye(m2), (P, m2, m2)).copy()
    eye = np.eye(m2)
    err = np.zeros(P)
    idx = np.arange(m2)
    for it in range(max_passes + 1):
        Ac = basis.to_complex(A)
        Lk = Ac[:, :, idx, idx].mean(axis=1)  # (P, 2n)
        Rh = np.fft.fft(np.where(ob[:, None], Ac, 0.0), axis=1) / ns  # (P, m, 2n, 2n)
        divs = 2j * m[None, :, None, None] - (Lk[:, None, :, None] - Lk[:, None, None, :])
        Rmax = np.max(np.abs(Rh), axis=1)
        dmin = np.min(np.abs(divs), axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.where(ob, Rmax * Rmax.transpose(0, 2, 1) / dmin, 0.0).sum(axis=2).max(axis=1)
        err = np.nan_to_num(e, nan=np.inf)
        active = err > tol_exp
        if not np.any(active) or it == max_passes:
            break
        ia = np.nonzero(active)[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            Ph = np.where(ob[ia, None], Rh[ia] / divs[ia], 0.0)
        Ph[:, nyq] = 0.0
        Ph = np.nan_to_num(Ph)
        Pt = basis.to_real(np.fft.ifft(Ph, axis=1) * ns)
        dPt = basis.to_real(np.fft.ifft(Ph * (2j * m)[None, :, None, None], axis=1) * ns)
        Aa = A[ia]
        X = Aa + Aa @ Pt - dPt
        IP = Pt + eye
        A[ia] = np.linalg.solve(IP, X)
        T0[ia] = T0[ia] @ IP[:, 0]
    return A, T0, err


def _real_coefficients(Dh, b: _Basis):
    """A self-conjugate block's harmonics (Q, ns, s, s) as the real trigonometric
    interpolant of its real-basis form: (Q, 2, ns/2 + 1, s, s), the C and S of
    ``D(tau) = sum_m C_m cos 2m tau - S_m sin 2m tau`` (m = 0 .. ns/2)."""
    Q, ns, s, _ = Dh.shape
    nh = ns // 2
    H = b.to_real(Dh[:, :nh + 1], real=False)  # harmonics 0 .. nh - 1, then Nyquist
    w = np.full(nh + 1, 2.0)
    w[0] = w[nh] = 1.0
    H = H * w[None, :, None, None]
    return np.stack([H.real, H.imag], axis=1)


def _node_trig(kind, ncoef: int, steps: int, period: float):
    """The trigonometric factors of :func:`_node_values` at every DOP853 stage node of
    ``steps`` equal steps, node ``j * stages + st`` at tau = (j + c_st) h: for a complex
    block (``kind`` None, ``ncoef`` harmonics in numpy's fft order) ``exp(2 i m tau)``; else
    (``ncoef`` = ns/2 + 1 real coefficients) ``cos 2 m tau`` beside ``-sin 2 m tau``, so
    that one matrix product sums both (two products and their difference took five times
    as long). They depend on the step count only: every block integrated with it shares
    them."""
    tau = ((np.arange(steps)[:, None] + _C[None, :]) * (period / steps)).ravel()
    if kind is None:
        return np.exp(2j * np.outer(tau, _harmonics(ncoef)))
    arg = 2.0 * np.outer(tau, np.arange(ncoef))
    return np.hstack([np.cos(arg), -np.sin(arg)])


def _node_values(coef, kind, trig):
    """A block's coefficient matrix at every stage node of :func:`_node_trig`'s ``trig``:
    (Q, steps * stages, s, s); one matrix product over all blocks of the batch. ``kind``
    None: ``coef`` are the complex harmonics (Q, ns, s, s) (numpy's fft order); else the
    real coefficients of :func:`_real_coefficients`."""
    nodes = trig.shape[0]
    if kind is None:
        Q, ns, s, _ = coef.shape
        D = trig @ coef.transpose(1, 0, 2, 3).reshape(ns, Q * s * s)
    else:  # the C_m, then the S_m, against trig's cosines, then its minus sines
        Q, _, nh1, s, _ = coef.shape
        D = trig @ coef.transpose(1, 2, 0, 3, 4).reshape(2 * nh1, Q * s * s)
    return np.ascontiguousarray(D.reshape(nodes, Q, s, s).transpose(1, 0, 2, 3))


def _rk_nodes(Dn, steps: int, period: float):
    """DOP853 with ``steps`` fixed steps of w' = D(tau) w, W(0) = I, D at the stage nodes
    (Q, steps * stages, s, s) from :func:`_node_values`: W (Q, s, s). Compiled when numba
    is available."""
    Q, _, s, _ = Dn.shape
    kernel = _compiled("nodes_kernel")
    out = None if kernel is None else kernel(Dn, int(steps), float(period), _A, _B)
    if out is not None:
        return out
    h = period / steps
    W = np.broadcast_to(np.eye(s, dtype=Dn.dtype), (Q, s, s)).copy()
    k = np.empty((_NS, Q, s, s), Dn.dtype)
    for j in range(steps):
        for st in range(_NS):
            Z = W if st == 0 else W + h * np.tensordot(_A[st, :st], k[:st], axes=(0, 0))
            k[st] = Dn[:, j * _NS + st] @ Z
        W = W + h * np.tensordot(_B, k, axes=(0, 0))
    return W


def _block_bound(Dh):
    """Frequency bound of each block w' = D w (per unit tau): |eig(mean)| + deviation."""
    mean = Dh[:, 0]
    w = np.max(np.abs(np.linalg.eigvals(mean)), axis=1) if mean.shape[-1] > 0 else 0
    dev = np.sum(np.sqrt(np.sum(np.abs(Dh[:, 1:]) ** 2, axis=(2, 3))), axis=1)  # Frobenius
    return w + dev


def _compiled(name: str):
    """The numba kernel ``name`` of :mod:`_decoupled_kernel`, or None (numba missing, a
    compiler failure earlier in this process, or ``UJOINT_FLOQUET=numpy``)."""
    import os
    if _KERNEL_FAILED or os.environ.get("UJOINT_FLOQUET", "").lower() == "numpy":
        return None
    try:
        from . import _decoupled_kernel
    except ImportError:
        return None
    fn = getattr(_decoupled_kernel, name)

    def guarded(*args):
        global _KERNEL_FAILED
        try:
            return fn(*args)
        except Exception as exc:  # a compiler problem must not stop the analysis
            import warnings
            _KERNEL_FAILED = True
            warnings.warn(f"compiled kernel {name} unavailable ({exc}); using numpy",
                          RuntimeWarning)
            return None
    return guarded


def _decoupled_harmonics(lam, A, basis, labels, tol_exp):
    """:func:`_decouple`, then the harmonics of the result in the complex basis (P, ns, 2n,
    2n); compiled when numba is available (``A`` is overwritten either way)."""
    kernel = _compiled("decouple_kernel")
    out = None if kernel is None else kernel(
        A, labels.astype(np.int64), basis.k, basis.partner.astype(np.int64), float(tol_exp),
        MAX_PASSES)
    if out is not None:
        T0, err, Ah = out
        return Ah, T0, err
    A, T0, err = _decouple(lam, A, basis, labels, tol_exp)
    return np.fft.fft(basis.to_complex(A), axis=1) / A.shape[1], T0, err


@dataclass
class _Blocks:
    """The decoupled chunk: one entry per integrated (point, cluster) block, grouped by
    block size so that every group is one batched array."""

    # (points (Q,), state indices (Q, s), coefficients, theta (Q,), steps (Q,), kind): kind
    # None: a complex block, Dh (Q, ns, s, s) its harmonics (numpy's fft order); kind k_b:
    # a self-conjugate block with k_b pairs, in its real basis, (Q, 2, ns/2 + 1, s, s) the
    # cosine and sine coefficients (see _real_coefficients)
    groups: list
    dec_err: np.ndarray  # (P,) bound of the neglected coupling on the exponents
    tail: np.ndarray  # (P,) size of the top harmonics, times the period
    T0: np.ndarray  # (P, 2n, 2n) the change of variables at tau = 0 (real modal basis)
    Wr: np.ndarray  # (P, 2n, 2n) the real modal basis
    basis: _Basis


def _prepare(sys: HillSystem, ns: int, tol: float, h_omega: float, min_steps: int,
             max_steps: int, eig) -> _Blocks:
    """Modal form, clusters, decoupling and block step counts of every point of ``sys``;
    ``eig``: ``np.linalg.eig`` of the points' means, all with the same number of pairs."""
    T = sys.period
    dk, dc_, A0 = _mean_matrix(sys, ns)
    k, lam, V = _eigen(*eig)
    basis = _Basis(k, A0.shape[1] - 2 * k)
    A, Wr, _ = _modal(sys, ns, dk, dc_, A0, lam, V, basis)
    labels = _labels(lam, A, basis)
    # exponent tolerance: d rho = rho T d mu; keep the decoupling well below tol
    Ah, T0, dec_err = _decoupled_harmonics(lam, A, basis, labels, 0.05 * tol / T)
    m = _harmonics(ns)
    top = np.abs(m) >= ns // 2 - 1
    tail = np.max(np.abs(Ah[:, top]), axis=(1, 2, 3)) * T
    # blocks: the states of each cluster, contiguous once sorted by label; a cluster's
    # conjugate has the conjugate monodromy, so only one of the two is integrated
    P, m2 = labels.shape
    order = np.argsort(labels, axis=1, kind="stable")
    counts = np.zeros((P, m2), dtype=int)
    np.add.at(counts, (np.arange(P)[:, None], labels), 1)
    starts = np.cumsum(counts, axis=1) - counts
    conj_label = labels[:, basis.partner]  # label of the conjugate of each state
    keep = (counts > 0) & (conj_label >= np.arange(m2)[None, :])
    self_conj = conj_label == np.arange(m2)[None, :]
    groups = []
    for s in np.unique(counts[keep]):
        pts, lab = np.nonzero(keep & (counts == s))
        idx = order[pts[:, None], starts[pts, lab][:, None] + np.arange(s)[None, :]]
        own = self_conj[pts, lab]
        kb = np.sum(idx < basis.k, axis=1)  # conjugate pairs inside a self-conjugate block
        for sel, kind in [(~own, None)] + [(own & (kb == v), int(v)) for v in np.unique(kb[own])]:
            if not np.any(sel):
                continue
            p_, i_ = pts[sel], idx[sel]
            Dh = Ah[p_[:, None, None, None], np.arange(ns)[None, :, None, None],
                    i_[:, None, :, None], i_[:, None, None, :]]
            # a complex block turns with its mean frequency; a self-conjugate one has none
            theta = np.zeros(len(p_)) if kind is not None else \
                np.take_along_axis(lam[p_], i_, axis=1).imag.mean(axis=1)
            Dh[:, 0] -= 1j * theta[:, None, None] * np.eye(s)
            need = np.maximum(T * _block_bound(Dh) / h_omega, min_steps)
            bad = ~(need <= max_steps)
            if np.any(bad):
                b = int(np.argmax(bad))
                raise InputError(f"Floquet engine (decoupled): point {p_[b]} of this batch needs "
                                 f"{need[b]:.3g} steps per period for a block of {s} states "
                                 f"(at most {max_steps}); speed too low against its low modes")
            if kind is not None:
                Dh = _real_coefficients(Dh, _Basis(kind, s - 2 * kind))
            groups.append((p_, i_, Dh, theta, (8 * np.ceil(need / 8)).astype(np.int64), kind))
    return _Blocks(groups, dec_err, tail, T0, Wr, basis)


def _mean_eig(sys: HillSystem, ns: int):
    """``np.linalg.eig`` of every point's period-mean first-order matrix (mean over ns
    samples, as in :func:`_prepare`)."""
    return np.linalg.eig(_mean_matrix(sys, ns)[2])


def estimate_cost(sys: HillSystem, h_omega: float = 0.35, n_samples: int = 16,
                  tol: float = 1e-10, min_steps: int = 16) -> np.ndarray:
    """Block steps per period each point will need with these settings of
    :func:`monodromy_decoupled` (decoupling, no integration)."""
    out = np.zeros(sys.n_points, dtype=int)
    lam, V = _mean_eig(sys, n_samples)
    for part in _by_pairs(lam):
        bl = _prepare(sys.take(part), n_samples, tol, h_omega, min_steps, np.inf,
                      (lam[part], V[part]))
        for pts, _, _, _, steps, _ in bl.groups:
            np.maximum.at(out, part[pts], steps)
    return out


def _coarse(steps):
    """About 4/5 of the steps, a multiple of 8 (the Richardson rerun)."""
    return np.minimum(8 * np.ceil(0.8 * steps / 8), steps - 8).astype(np.int64)


def _integrate(groups, period, coarse=False):
    """Monodromy of every block of ``groups``: a list of W (Q, s, s), one per group (real
    for the self-conjugate blocks); ``coarse``: with :func:`_coarse` steps. Blocks of
    equal step count share one evaluation of their coefficients at the nodes."""
    out = []
    for pts, idx, coef, _, st, kind in groups:
        s = idx.shape[1]
        st = _coarse(st) if coarse else st
        W = np.empty((len(pts), s, s), float if kind is not None else complex)
        ncoef = coef.shape[1] if kind is None else coef.shape[2]
        for n in np.unique(st):
            sel = np.nonzero(st == n)[0]
            per = max(1, int(NODE_BYTES / (n * _NS * s * s * 16)))
            trig = _node_trig(kind, ncoef, int(n), period)
            for c0 in range(0, len(sel), per):
                part = sel[c0:c0 + per]
                W[part] = _rk_nodes(_node_values(coef[part], kind, trig), int(n), period)
        out.append(W)
    return out


def _richardson(bl: _Blocks, Ws, period) -> float:
    """Integration error of the spectral radius from a rerun of every block with 4/5 of
    the steps (order 8)."""
    Wc = _integrate(bl.groups, period, coarse=True)
    e = 0.0
    for (_, _, _, _, st, _), W, W2 in zip(bl.groups, Ws, Wc):
        rf = np.max(np.abs(np.linalg.eigvals(W)), axis=1)
        rc = np.max(np.abs(np.linalg.eigvals(W2)), axis=1)
        e = max(e, float(np.max(np.abs(rf - rc) / ((st / _coarse(st)) ** ORDER - 1.0))))
    return e


def _run_chunk(sys, ns, tol, h_omega, min_steps, max_steps, keep_matrices, eig):
    """All points of one chunk: decouple, then integrate every (point, cluster) block."""
    P, m2 = sys.n_points, 2 * sys.n_dof
    T = sys.period
    bl = _prepare(sys, ns, tol, h_omega, min_steps, max_steps, eig)
    Ws = _integrate(bl.groups, T)
    mult = np.empty((P, m2), complex)
    logdet = np.zeros(P, complex)
    steps_used = np.zeros(P, dtype=int)
    Sd = np.zeros((P, m2, m2), complex) if keep_matrices else None
    floor = np.zeros(P)
    partner = bl.basis.partner
    for (pts, idx, _, theta, st, kind), W in zip(bl.groups, Ws):
        s = idx.shape[1]
        ph = np.exp(1j * theta * T)
        ev = np.linalg.eigvals(W) * ph[:, None]
        sign, ld = np.linalg.slogdet(W)
        ld = ld + np.log(sign) + 1j * theta * T * s
        own = kind is not None  # a self-conjugate cluster; else its conjugate is implied
        cj = partner[idx]
        mult[pts[:, None], idx] = ev
        np.add.at(logdet, pts, ld)  # a point may have several blocks of one size
        if not own:
            mult[pts[:, None], cj] = ev.conj()
            np.add.at(logdet, pts, ld.conj())
        # round-off of the block determinants (see floquet.sorted_checked)
        np.add.at(floor, pts, (1 if own else 2) * s * np.finfo(float).eps * np.linalg.cond(W))
        np.maximum.at(steps_used, pts, st)
        if keep_matrices:
            Wc = _Basis(kind, s - 2 * kind).to_complex(W) if own else W
            Wp = Wc * ph[:, None, None]
            Sd[pts[:, None, None], idx[:, :, None], idx[:, None, :]] = Wp
            if not own:
                Sd[pts[:, None, None], cj[:, :, None], cj[:, None, :]] = Wp.conj()
    S = None
    if keep_matrices:
        Sr = bl.basis.to_real(Sd)
        S = bl.Wr @ bl.T0 @ Sr @ np.linalg.inv(bl.T0) @ np.linalg.inv(bl.Wr)
    rho = np.max(np.abs(mult), axis=1)
    err = rho * (T * bl.dec_err + bl.tail)
    return mult, logdet, steps_used, err, S, floor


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
    floor = np.empty(P)
    S = np.empty((P, m2, m2)) if keep_matrices else None
    chunk = max(8, int(CHUNK_BYTES / (n_samples * m2 * m2 * 16)))
    lam, V = _mean_eig(sys, n_samples)
    pick = np.unique(np.linspace(0, P - 1, min(n_check, P)).astype(int)) if n_check else []
    err_int = 0.0
    for group in _by_pairs(lam):
        for c0 in range(0, len(group), chunk):
            part = group[c0:c0 + chunk]
            out = _run_chunk(sys.take(part), n_samples, tol, h_omega, min_steps, max_steps,
                             keep_matrices, (lam[part], V[part]))
            mult[part], logdet[part], steps[part], err[part] = out[:4]
            floor[part] = out[5]
            if keep_matrices:
                S[part] = out[4]
        # the integration error, from a sample of the points (rerun with fewer steps)
        sample = group[np.isin(group, pick)]
        if len(sample):
            bl = _prepare(sys.take(sample), n_samples, tol, h_omega, min_steps, max_steps,
                          (lam[sample], V[sample]))
            err_int = max(err_int, _richardson(bl, _integrate(bl.groups, sys.period),
                                               sys.period))
    err += err_int
    if not np.all(np.isfinite(mult)):
        bad = int(np.argmax(~np.isfinite(mult).all(axis=1)))
        raise SolverError(f"Floquet engine (decoupled): point {bad} overflowed")
    mult, liou = sorted_checked(mult, logdet, sys, liouville_tol, "Floquet engine (decoupled)",
                                floor)
    return FloquetResult(multipliers=mult, spectral_radius=np.abs(mult[:, 0]), steps=steps,
                         error_estimate=float(np.max(err)), liouville_error=liou,
                         period=sys.period, monodromy=S, point_error=err)
