"""Compiled (numba) form of :func:`floquet._monodromy_fixed`: the same fixed-step DOP853
integration in Nystrom form, one grid point per iteration of a parallel loop, so all cores
work and the small matrices stay in cache. Imported only when numba is available; the
numpy form is the reference and the tests check that both agree to round-off.
"""

import numba as nb
import numpy as np


@nb.njit(parallel=True, cache=True)
def monodromy_kernel(K, C, wK, wC, h, steps, A, A2, B, bA, c):
    """K: (P, nK, n, n), C: (P, nC, n, n), wK: (nK, steps, stages), wC likewise."""
    P, nK, n, _ = K.shape
    nC = C.shape[1]
    NS = A.shape[0]
    m = 2 * n
    out = np.zeros((P, m, m))
    hA = h * A
    hhA2 = h * h * A2
    hB = h * B
    hhbA = h * h * bA
    hc = h * c
    for p in nb.prange(P):
        Y1 = np.zeros((n, m))
        Y2 = np.zeros((n, m))
        for i in range(n):
            Y1[i, i] = 1.0
            Y2[i, n + i] = 1.0
        g = np.zeros((NS, n, m))
        Z1 = np.empty((n, m))
        Z2 = np.empty((n, m))
        Ks = np.empty((n, n))
        Cs = np.empty((n, n))
        Kp = K[p]
        Cp = C[p]
        for j in range(steps):
            for s in range(NS):
                for a in range(n):
                    for b in range(m):
                        Z1[a, b] = Y1[a, b] + hc[s] * Y2[a, b]
                        Z2[a, b] = Y2[a, b]
                for i in range(s):
                    w1 = hhA2[s, i]
                    w2 = hA[s, i]
                    for a in range(n):
                        for b in range(m):
                            Z1[a, b] += w1 * g[i, a, b]
                            Z2[a, b] += w2 * g[i, a, b]
                Ks[:, :] = 0.0
                Cs[:, :] = 0.0
                for k in range(nK):
                    w = wK[k, j, s]
                    for a in range(n):
                        for b in range(n):
                            Ks[a, b] += w * Kp[k, a, b]
                for k in range(nC):
                    w = wC[k, j, s]
                    for a in range(n):
                        for b in range(n):
                            Cs[a, b] += w * Cp[k, a, b]
                for a in range(n):
                    for b in range(m):
                        g[s, a, b] = 0.0
                    for k in range(n):
                        x1 = Ks[a, k]
                        x2 = Cs[a, k]
                        for b in range(m):
                            g[s, a, b] -= x1 * Z1[k, b] + x2 * Z2[k, b]
            for a in range(n):
                for b in range(m):
                    Y1[a, b] += h * Y2[a, b]
            for i in range(NS):
                w1 = hhbA[i]
                w2 = hB[i]
                for a in range(n):
                    for b in range(m):
                        Y1[a, b] += w1 * g[i, a, b]
                        Y2[a, b] += w2 * g[i, a, b]
        for a in range(n):
            for b in range(m):
                out[p, a, b] = Y1[a, b]
                out[p, n + a, b] = Y2[a, b]
    return out
