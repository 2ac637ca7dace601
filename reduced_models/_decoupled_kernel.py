"""Compiled (numba) block integration of :mod:`decoupled`: every (point, cluster) block
``w' = D(tau) w`` with ``D`` given by its trigonometric interpolant, fixed-step DOP853, one
block per iteration of a parallel loop. The numpy form in :mod:`decoupled` is the
reference; the tests check both agree to round-off."""

import numba as nb
import numpy as np


@nb.njit(parallel=True, cache=True)
def blocks_kernel(D, off, size, steps, harm, period, A, B, c):
    """D: flat complex coefficients, block b at off[b] as (ns, s, s); returns flat W
    (block b at sum of s^2 of earlier blocks, as (s, s))."""
    nb_ = size.shape[0]
    ns = harm.shape[0]
    NS = A.shape[0]
    woff = np.zeros(nb_ + 1, dtype=np.int64)
    for b in range(nb_):
        woff[b + 1] = woff[b] + size[b] * size[b]
    out = np.zeros(woff[nb_], dtype=np.complex128)
    for b in nb.prange(nb_):
        s = size[b]
        h = period / steps[b]
        Dh = D[off[b]:off[b] + ns * s * s].reshape((ns, s, s))
        W = np.zeros((s, s), dtype=np.complex128)
        for i in range(s):
            W[i, i] = 1.0
        k = np.zeros((NS, s, s), dtype=np.complex128)
        Z = np.empty((s, s), dtype=np.complex128)
        Dn = np.empty((s, s), dtype=np.complex128)
        E = np.empty(ns, dtype=np.complex128)
        for j in range(steps[b]):
            for st in range(NS):
                tau = (j + c[st]) * h
                for q in range(ns):
                    E[q] = np.exp(2j * harm[q] * tau)
                for a in range(s):
                    for e in range(s):
                        acc = 0j
                        for q in range(ns):
                            acc += E[q] * Dh[q, a, e]
                        Dn[a, e] = acc
                for a in range(s):
                    for e in range(s):
                        Z[a, e] = W[a, e]
                for i in range(st):
                    w = h * A[st, i]
                    if w != 0.0:
                        for a in range(s):
                            for e in range(s):
                                Z[a, e] += w * k[i, a, e]
                for a in range(s):
                    for e in range(s):
                        acc = 0j
                        for q in range(s):
                            acc += Dn[a, q] * Z[q, e]
                        k[st, a, e] = acc
            for i in range(NS):
                w = h * B[i]
                if w != 0.0:
                    for a in range(s):
                        for e in range(s):
                            W[a, e] += w * k[i, a, e]
        o = woff[b]
        for a in range(s):
            for e in range(s):
                out[o + a * s + e] = W[a, e]
    return out
