"""Compiled (numba) kernels of :mod:`decoupled`, one point or block per iteration of a
parallel loop, every array of one iteration small enough to stay in cache:

* :func:`cluster_kernel`: the clusters of every point;
* :func:`decouple_kernel`: the decoupling passes in the real modal basis;
* :func:`nodes_kernel`: every (point, cluster) block ``w' = D(tau) w`` over one period,
  fixed-step DOP853, with D given at the stage nodes (evaluated from the block's
  trigonometric interpolant by one matrix product in :mod:`decoupled`).

The numpy forms in :mod:`decoupled` are the reference; the tests check that both agree
to round-off. Moduli are compared squared: a complex ``abs`` (hypot) costs more than the
rest of these loops.
"""

import numba as nb
import numpy as np

NEUMANN_MAX = 6  # terms of (I + P)^-1 = sum (-P)^j worth more than an elimination


@nb.njit(cache=True, inline="always")
def _abs2(z):
    return z.real * z.real + z.imag * z.imag


@nb.njit(cache=True)
def _to_complex(X, k, out):
    """out = U^H X U for a complex (m2, m2) X (layout of decoupled._Basis)."""
    m2 = X.shape[0]
    s = np.sqrt(0.5)
    Y = np.empty((m2, m2), dtype=np.complex128)
    for i in range(k):
        for j in range(m2):
            a, b = X[i, j], X[k + i, j]
            Y[i, j] = s * (a - 1j * b)
            Y[k + i, j] = s * (a + 1j * b)
    for i in range(2 * k, m2):
        for j in range(m2):
            Y[i, j] = X[i, j]
    for i in range(m2):
        for j in range(k):
            a, b = Y[i, j], Y[i, k + j]
            out[i, j] = s * (a + 1j * b)
            out[i, k + j] = s * (a - 1j * b)
        for j in range(2 * k, m2):
            out[i, j] = Y[i, j]


@nb.njit(cache=True)
def _to_real(X, k, out):
    """out = U X U^H (complex; real in time once summed over +-m) for a complex (m2, m2) X."""
    m2 = X.shape[0]
    s = np.sqrt(0.5)
    Z = np.empty((m2, m2), dtype=np.complex128)
    for i in range(k):
        for j in range(m2):
            u, lo = X[i, j], X[k + i, j]
            Z[i, j] = s * (u + lo)
            Z[k + i, j] = 1j * s * (u - lo)
    for i in range(2 * k, m2):
        for j in range(m2):
            Z[i, j] = X[i, j]
    for i in range(m2):
        for j in range(k):
            u, lo = Z[i, j], Z[i, k + j]
            out[i, j] = s * (u + lo)
            out[i, k + j] = -1j * s * (u - lo)
        for j in range(2 * k, m2):
            out[i, j] = Z[i, j]


@nb.njit(cache=True)
def _solve(M, X):
    """X <- M^-1 X by Gaussian elimination with partial pivoting; M is overwritten."""
    n = M.shape[0]
    q = X.shape[1]
    for c in range(n):
        p = c
        mx = abs(M[c, c])
        for r in range(c + 1, n):
            if abs(M[r, c]) > mx:
                mx = abs(M[r, c])
                p = r
        if p != c:
            for j in range(n):
                t = M[c, j]
                M[c, j] = M[p, j]
                M[p, j] = t
            for j in range(q):
                t = X[c, j]
                X[c, j] = X[p, j]
                X[p, j] = t
        inv = 1.0 / M[c, c]
        for r in range(c + 1, n):
            f = M[r, c] * inv
            if f != 0.0:
                for j in range(c + 1, n):
                    M[r, j] -= f * M[c, j]
                for j in range(q):
                    X[r, j] -= f * X[c, j]
    for c in range(n - 1, -1, -1):
        inv = 1.0 / M[c, c]
        for j in range(q):
            X[c, j] *= inv
        for r in range(c):
            f = M[r, c]
            if f != 0.0:
                for j in range(q):
                    X[r, j] -= f * X[c, j]


@nb.njit(parallel=True, cache=True)
def decouple_kernel(A, labels, k, partner, tol_exp, max_passes):
    """The decoupling passes of :func:`decoupled._decouple`, one point per iteration.

    A: (P, ns, m2, m2) real samples in the real modal basis, transformed in place.
    Returns (T0 (P, m2, m2), err (P,), Ah (P, ns, m2, m2) complex harmonics of the
    complex-basis system in numpy's fft order)."""
    P, ns, m2, _ = A.shape
    nh = ns // 2  # harmonics 0 .. nh - 1 carry P; nh is Nyquist
    F = np.empty((2 * (nh + 1), ns))
    for m in range(nh + 1):
        for t in range(ns):
            F[m, t] = np.cos(2 * np.pi * m * t / ns) / ns
            F[nh + 1 + m, t] = -np.sin(2 * np.pi * m * t / ns) / ns
    G = np.empty((ns, 2 * nh))
    for t in range(ns):
        for m in range(nh):
            c = 1.0 if m == 0 else 2.0
            G[t, m] = c * np.cos(2 * np.pi * m * t / ns)
            G[t, nh + m] = -c * np.sin(2 * np.pi * m * t / ns)
    T0 = np.zeros((P, m2, m2))
    err = np.zeros(P)
    Ahc = np.empty((P, ns, m2, m2), dtype=np.complex128)
    for p in nb.prange(P):
        Ap = A[p]
        lab = labels[p]
        for i in range(m2):
            T0[p, i, i] = 1.0
        Hr = np.empty((2 * (nh + 1), m2 * m2))
        Hc = np.empty((nh + 1, m2, m2), dtype=np.complex128)
        Xc = np.empty((m2, m2), dtype=np.complex128)
        Pc = np.empty((m2, m2), dtype=np.complex128)
        Pr = np.empty((m2, m2), dtype=np.complex128)
        Ph = np.zeros((2 * nh, 2 * m2 * m2))  # [Re; Im] of (P_m, 2im P_m), m < nh
        L = np.empty(m2, dtype=np.complex128)
        R2 = np.empty((m2, m2))
        for it in range(max_passes + 1):
            Hr[:, :] = np.dot(F, Ap.reshape((ns, m2 * m2)))
            for m in range(nh + 1):
                for i in range(m2):
                    for j in range(m2):
                        Xc[i, j] = Hr[m, i * m2 + j] + 1j * Hr[nh + 1 + m, i * m2 + j]
                _to_complex(Xc, k, Hc[m])
            for i in range(m2):
                L[i] = Hc[0, i, i]
            for i in range(m2):
                for j in range(m2):
                    r = 0.0
                    for m in range(nh + 1):
                        r = max(r, _abs2(Hc[m, i, j]))
                    R2[i, j] = r
            e = 0.0
            for i in range(m2):
                row = 0.0
                for j in range(m2):
                    if lab[i] == lab[j]:
                        continue
                    # harmonic -m of (i, j) is the conjugate of harmonic m of the partners
                    ii, jj = partner[i], partner[j]
                    r1 = max(R2[i, j], R2[ii, jj])
                    r2 = max(R2[j, i], R2[jj, ii])
                    # the smallest |2 i m - d| over m = -nh .. nh-1 is at the m nearest Im d / 2
                    d = L[i] - L[j]
                    mm = min(max(np.round(0.5 * d.imag), -nh), nh - 1)
                    dmin = np.sqrt(d.real ** 2 + (2 * mm - d.imag) ** 2)
                    row += np.sqrt(r1 * r2) / dmin if dmin > 0 else np.inf
                e = max(e, row)
            err[p] = e
            if not (e > tol_exp) or it == max_passes:
                break
            for m in range(nh):
                for i in range(m2):
                    for j in range(m2):
                        if lab[i] == lab[j]:
                            Pc[i, j] = 0.0
                        else:
                            dv = 2j * m - (L[i] - L[j])
                            d2 = _abs2(dv)
                            Pc[i, j] = Hc[m, i, j] * np.conj(dv) * (1.0 / d2) if d2 > 0 else 0.0
                _to_real(Pc, k, Pr)
                for i in range(m2):
                    for j in range(m2):
                        v = Pr[i, j]
                        dv = 2j * m * v
                        o = i * m2 + j
                        Ph[m, o] = v.real
                        Ph[nh + m, o] = v.imag
                        Ph[m, m2 * m2 + o] = dv.real
                        Ph[nh + m, m2 * m2 + o] = dv.imag
            S = np.dot(G, Ph)  # (ns, 2 m2^2): P(t) and P'(t)
            for t in range(ns):
                Pt = S[t, :m2 * m2].reshape((m2, m2))
                X = np.dot(Ap[t], Pt)
                M = Pt.copy()
                for i in range(m2):
                    M[i, i] += 1.0
                    for j in range(m2):
                        X[i, j] += Ap[t, i, j] - S[t, m2 * m2 + i * m2 + j]
                if t == 0:
                    T0[p] = np.dot(T0[p], M)
                # (I + P)^-1 X: by its Neumann series when P is small enough that a few
                # terms reach round-off (the later passes), else by elimination
                pn = 0.0
                for i in range(m2):
                    r = 0.0
                    for j in range(m2):
                        r += abs(Pt[i, j])
                    pn = max(pn, r)
                terms = NEUMANN_MAX + 1
                if pn < 0.5:
                    terms = int(np.ceil(np.log(1e-17) / np.log(max(pn, 1e-300))))
                if terms <= NEUMANN_MAX:
                    Y = X.copy()
                    for _ in range(terms - 1):  # Y <- X - P Y: error |P|^terms |X|
                        Y = X - np.dot(Pt, Y)
                    Ap[t] = Y
                else:
                    _solve(M, X)
                    Ap[t] = X
        # the system's harmonics in the complex basis, all of numpy's fft order
        for m in range(nh + 1):
            for i in range(m2):
                for j in range(m2):
                    Ahc[p, m, i, j] = Hc[m, i, j]
        for m in range(1, nh):
            for i in range(m2):
                for j in range(m2):
                    Ahc[p, ns - m, i, j] = np.conj(Hc[m, partner[i], partner[j]])
    return T0, err, Ahc


@nb.njit(parallel=True, cache=True)
def cluster_kernel(A, k, lam, eps, mh):
    """:func:`decoupled._labels` (the numpy form), one point per iteration:
    the label (smallest state index of its component) of every state, where states i, j
    are joined when ``max_t |A_c(t) - diag mean|_ij`` (either way round) exceeds
    ``eps min_|m|<=mh |2 i m - (lam_i - lam_j)|``."""
    P, ns, m2, _ = A.shape
    out = np.empty((P, m2), dtype=np.int64)
    for p in nb.prange(P):
        Xc = np.empty((m2, m2), dtype=np.complex128)
        Ac = np.empty((ns, m2, m2), dtype=np.complex128)
        for t in range(ns):
            for i in range(m2):
                for j in range(m2):
                    Xc[i, j] = A[p, t, i, j]
            _to_complex(Xc, k, Ac[t])
        for i in range(m2):
            mean = 0j
            for t in range(ns):
                mean += Ac[t, i, i]
            mean /= ns
            for t in range(ns):
                Ac[t, i, i] -= mean
        c2 = np.zeros((m2, m2))  # squared moduli: no square roots in the loop
        for t in range(ns):
            for i in range(m2):
                for j in range(m2):
                    c2[i, j] = max(c2[i, j], _abs2(Ac[t, i, j]))
        lab = np.arange(m2)
        for i in range(m2):
            for j in range(i + 1, m2):
                d = lam[p, i] - lam[p, j]
                mm = min(max(np.round(0.5 * d.imag), -mh), mh)  # the nearest harmonic
                div2 = d.real ** 2 + (2 * mm - d.imag) ** 2
                if div2 * eps * eps < max(c2[i, j], c2[j, i]):
                    # union: relabel the larger label to the smaller one
                    a, b = lab[i], lab[j]
                    if a != b:
                        lo, hi = min(a, b), max(a, b)
                        for q in range(m2):
                            if lab[q] == hi:
                                lab[q] = lo
        out[p] = lab
    return out


@nb.njit(parallel=True, cache=True)
def nodes_kernel(D, steps, period, A, B):
    """DOP853 over one period of the blocks ``w' = D(tau) w``, W(0) = I, with D (Q,
    steps * stages, s, s) given at every stage node: node ``j * stages + st`` at
    tau = (j + c_st) h. Real or complex; returns W (Q, s, s)."""
    Q, _, s, _ = D.shape
    NS = A.shape[0]
    h = period / steps
    out = np.zeros((Q, s, s), dtype=D.dtype)
    for b in nb.prange(Q):
        Dn = D[b]
        W = out[b]
        for i in range(s):
            W[i, i] = 1.0
        k = np.zeros((NS, s, s), dtype=D.dtype)
        Z = np.empty((s, s), dtype=D.dtype)
        for j in range(steps):
            for st in range(NS):
                for a in range(s):
                    for e in range(s):
                        Z[a, e] = W[a, e]
                for i in range(st):
                    w = h * A[st, i]
                    if w != 0.0:
                        for a in range(s):
                            for e in range(s):
                                Z[a, e] += w * k[i, a, e]
                node = j * NS + st
                for a in range(s):
                    for e in range(s):
                        acc = Dn[node, a, 0] * Z[0, e]
                        for q in range(1, s):
                            acc += Dn[node, a, q] * Z[q, e]
                        k[st, a, e] = acc
            for i in range(NS):
                w = h * B[i]
                if w != 0.0:
                    for a in range(s):
                        for e in range(s):
                            W[a, e] += w * k[i, a, e]
    return out
