"""Hill's method: Floquet exponents from the truncated Hill matrix (harmonic balance).

For ``x' = A(tau) x`` with period pi, ``A(tau) = sum_k A_k exp(2 i k tau)``, a Floquet
solution ``x = exp(mu tau) sum_l c_l exp(2 i l tau)`` gives the eigenproblem

    sum_j (A_{l-j} - 2 i l delta_lj) c_j = mu c_l,     l, j = -N .. N

(the Hill matrix, dimension 2n (2N + 1)). Each exponent appears with its copies
``mu + 2 i k``; the representatives are the 2n eigenvalues whose eigenvectors are centred in
the harmonic window (smallest ``|sum_l l |c_l|^2| / sum_l |c_l|^2``), where truncation
errs least. Multipliers ``exp(mu pi)``. Independent of the time-stepping engines: no
integration at all.

Convergence: every point is solved with N and with ``N + dN`` harmonics; the change of the
spectral radius is its error estimate, and N grows until it is below ``tol`` (or
``max_harmonics``, then the point is named). ``FloquetResult.steps`` holds the number of
harmonics N used. Liouville: ``exp(pi sum mu) = exp(-int tr C)`` is checked.
"""

from __future__ import annotations

import numpy as np

from ujoint.errors import InputError, SolverError

from .floquet import FloquetResult, HillSystem, sorted_checked

CHUNK_BYTES = 64e6


def fourier_coefficients(sys: HillSystem, n_fft: int = 64, cut: float = 1e-15):
    """A_k for k = -K..K, (P, 2K+1, 2n, 2n) complex, K the highest harmonic above ``cut``
    (relative to the largest coefficient)."""
    n, P = sys.n_dof, sys.n_points
    s = np.arange(n_fft) * (sys.period / n_fft)
    fk = np.fft.fft(np.asarray(sys.fK(s), float).reshape(sys.K.shape[0], n_fft), axis=1) / n_fft
    fc = np.fft.fft(np.asarray(sys.fC(s), float).reshape(sys.C.shape[0], n_fft), axis=1) / n_fft
    top = n_fft // 2 - 1
    size = np.maximum(np.abs(fk).max(axis=0), np.abs(fc).max(axis=0))
    K = int(max(k for k in range(top + 1) if size[k] > cut * size[0] or k == 0))
    ks = np.arange(-K, K + 1)
    A = np.zeros((P, len(ks), 2 * n, 2 * n), complex)
    A[:, K, :n, n:] = np.eye(n)
    A[:, :, n:, :n] = -np.einsum("km,kpij->pmij", fk[:, ks % n_fft], sys.K)
    A[:, :, n:, n:] = -np.einsum("km,kpij->pmij", fc[:, ks % n_fft], sys.C)
    return A, K


def hill_matrix(Ak, K, N):
    """The truncated Hill matrix for harmonics -N..N: (P, D, D), D = 2n (2N+1)."""
    P, _, m2, _ = Ak.shape
    L = 2 * N + 1
    H = np.zeros((P, L, m2, L, m2), complex)
    for l in range(L):
        for j in range(L):
            k = l - j
            if abs(k) <= K:
                H[:, l, :, j, :] = Ak[:, k + K]
        H[:, l, np.arange(m2), l, np.arange(m2)] -= 2j * (l - N)
    return H.reshape(P, L * m2, L * m2)


def exponents(Ak, K, N):
    """The 2n centred Floquet exponents of each point with N harmonics; (P, 2n)."""
    P, _, m2, _ = Ak.shape
    L = 2 * N + 1
    H = hill_matrix(Ak, K, N)
    mu, X = np.linalg.eig(H)
    w = np.abs(X.reshape(P, L, m2, L * m2)) ** 2
    w = w.sum(axis=2)  # (P, L, D)
    centre = np.einsum("l,pld->pd", np.arange(L) - N, w) / w.sum(axis=1)
    # one copy of every exponent family {mu + 2 i k}: candidates by how central their
    # eigenvector is; a candidate that is a copy of one already taken (same real part, imaginary
    # parts a whole number of 2 apart) is skipped unless 2n would not be reached otherwise
    # (genuinely double exponents, e.g. on a zone edge)
    out_mu = np.empty((P, m2), complex)
    out_c = np.empty((P, m2))
    for p in range(P):
        order = np.argsort(np.abs(centre[p]))
        taken, spare = [], []
        for i in order:
            z = mu[p, i] - 2j * np.round(centre[p, i])
            tol = 1e-7 * (1.0 + abs(z.real))
            dup = False
            for t in taken:
                zt = mu[p, t] - 2j * np.round(centre[p, t])
                dk = (z.imag - zt.imag) / 2.0
                if abs(z.real - zt.real) < tol and abs(dk - round(dk)) < 1e-7 * (1 + abs(dk)) and round(dk) != 0:
                    dup = True
                    break
            (spare if dup else taken).append(i)
            if len(taken) == m2:
                break
        sel = (taken + spare)[:m2]
        out_mu[p] = mu[p, sel]
        out_c[p] = centre[p, sel]
    mu, c = out_mu, out_c
    return mu - 2j * np.round(c), c  # shifted to the central copy


def hill_floquet(sys: HillSystem, harmonics: int | None = None, tol: float = 1e-10,
                 max_harmonics: int = 120, liouville_tol: float | None = 1e-8,
                 keep_matrices: bool = False) -> FloquetResult:
    """Floquet multipliers of every point of ``sys`` by Hill's method (module docstring).

    ``harmonics``: fixed N (no convergence loop; the estimate still compares N + dN).
    Options of the time-stepping engines (``h_omega``, ``n_check``, ...) passed to
    :func:`stability.floquet` are dropped there with a warning."""
    if keep_matrices:
        raise InputError("Hill's method has no monodromy matrix; use method='monodromy'")
    P, n = sys.n_points, sys.n_dof
    m2 = 2 * n
    Ak, K = fourier_coefficients(sys)
    # first guess: the harmonic spread of the modulation ~ its size over the spacing 2
    N0 = np.full(P, 6)
    if harmonics is not None:
        N0[:] = int(harmonics)
    Ncur = N0.copy()
    mu_out = np.empty((P, m2), complex)
    err = np.full(P, np.inf)
    prev = np.full(P, np.inf)
    todo = np.arange(P)
    while len(todo):
        for Nv in np.unique(Ncur[todo]):
            sel = todo[Ncur[todo] == Nv]
            dN = max(2, int(Nv) // 4)
            D = m2 * (2 * (Nv + dN) + 1)
            chunk = max(1, int(CHUNK_BYTES / (D * D * 16 * 3)))
            for c0 in range(0, len(sel), chunk):
                s = sel[c0:c0 + chunk]
                mu1, _ = exponents(Ak[s], K, int(Nv))
                mu2, _ = exponents(Ak[s], K, int(Nv) + dN)
                r1 = np.max(np.exp(np.pi * mu1.real), axis=1)
                r2 = np.max(np.exp(np.pi * mu2.real), axis=1)
                mu_out[s] = mu2
                err[s] = np.abs(r2 - r1)
                Ncur[s] = int(Nv) + dN
        if harmonics is not None:
            break
        # converged, or stagnating at round-off (the change no longer falls with N: near a
        # double multiplier rho moves like the square root of the round-off)
        bad = (err[todo] > tol) & ~((err[todo] >= 0.3 * prev[todo]) & (err[todo] < 1e-7))
        prev[todo] = err[todo]
        over = bad & (Ncur[todo] >= max_harmonics)
        if np.any(over):
            p = int(todo[np.argmax(over)])
            raise SolverError(f"Hill's method: point {p} not converged with {Ncur[p]} "
                              f"harmonics (spectral radius change {err[p]:.1e} > {tol:g})")
        todo = todo[bad]
        Ncur[todo] = np.minimum(np.ceil(Ncur[todo] * 1.5).astype(int), max_harmonics)
    mult = np.exp(np.pi * mu_out)
    mult, liou = sorted_checked(mult, np.pi * mu_out.sum(axis=1).real, sys, liouville_tol,
                                "Hill's method")
    return FloquetResult(multipliers=mult, spectral_radius=np.abs(mult[:, 0]), steps=Ncur,
                         error_estimate=float(np.max(err)), liouville_error=liou,
                         period=sys.period)
