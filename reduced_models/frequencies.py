"""Natural frequencies of the constant-coefficient part at Gamma = 0 (eqs 35-37).

Eigenvalues s of ``M x'' + C(nu) x' + K x = 0`` in the time ``Omega0 t``, so
``nu_n = Im s`` is the paper's dimensionless natural frequency Omega_n / Omega0 at the
driving speed ratio ``nu`` (gyroscopic terms grow with nu). Damping is kept; the reported
frequencies are damped frequencies and ``damping_ratio = -Re s / |s|``.

Whirl: an eigenvector's bearing-end orbit ``(u, v) e^{i w t}`` turns with the spin (+z) when
``Im(u conj(v)) > 0`` (forward), against it when < 0 (backward); ``planar`` when the orbit
is a line to round-off (at nu = 0 the planes decouple).
"""

from __future__ import annotations

import numpy as np

from ujoint.cases import check_nu
from ujoint.results import FrequencyResult

from .system import LinearModel


def _first_order(M, C, K):
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])


def modes_at_rest(model: LinearModel):
    """(nu_n ascending, V): the undamped modes of ``model`` at nu = 0, Gamma = 0 (columns of
    V in the model's coordinates q)."""
    import scipy.linalg

    M, _, K = model.constant_physical(0.0, 0.0)
    w2, V = scipy.linalg.eig(K, M)
    w2 = np.real(w2)
    order = np.argsort(w2)
    return np.sqrt(np.maximum(w2[order], 0.0)), np.real(V[:, order])


def lateral_share(model: LinearModel, M, shapes) -> np.ndarray:
    """The kinetic-energy share of the model's lateral coordinates (the first
    ``model.n_base``, where a model adds torsional ones) in each column of ``shapes`` (real
    or complex), with mass matrix ``M`` (the mass couples them to the twist)."""
    nb = getattr(model, "n_base", shapes.shape[0])
    e_lat = np.real(np.einsum("im,ij,jm->m", shapes[:nb].conj(), M[:nb, :nb], shapes[:nb]))
    return e_lat / np.real(np.einsum("im,ij,jm->m", shapes.conj(), M, shapes))


def whirl_of(model: LinearModel, shapes) -> list[str]:
    """forward, backward or planar for each column of ``shapes`` (module docstring): the
    sense of its bearing-end orbit; a planar mode (no spin, decoupled planes, or no motion at
    the bearing end) has no sense beyond round-off."""
    if getattr(model, "n_base", None) == 0:  # no lateral coordinate: every mode is torsional
        return ["torsional"] * shapes.shape[1]
    u, v = model.end_map() @ shapes
    sense = np.imag(u * np.conj(v)) / np.maximum(np.abs(u) ** 2 + np.abs(v) ** 2, 1e-300)
    return ["planar" if abs(x) < 1e-9 else "forward" if x > 0 else "backward" for x in sense]


def lateral_pairs(model: LinearModel, rest=None) -> np.ndarray:
    """The lateral mode pair of every at-rest mode (ascending; -1 for a torsional mode):
    modes whose energy lies mostly in the model's lateral coordinates (the first
    ``model.n_base``, where a model adds torsional ones, :mod:`.root_spin`) are numbered in
    pairs, the x- and y-plane modes of one order; the rest are torsional."""
    nu_n, V = modes_at_rest(model) if rest is None else rest
    lateral = lateral_share(model, model.constant_physical(0.0, 0.0)[0], V) >= 0.5
    out = np.full(len(nu_n), -1)
    out[lateral] = np.arange(int(lateral.sum())) // 2
    return out


def dominant_modes(model: LinearModel, X, nu: float, rest=None):
    """Index and energy share of the at-rest mode that dominates each column of ``X``,
    state vectors ``(q, q')`` with ``'`` = d/dtau at speed ratio ``nu``. The energy of mode k
    is ``nu_n,k^2 |eta_k|^2 + nu^2 |eta_k'|^2`` (``eta = V^-1 q``, velocities per Omega0 t).
    ``rest``: a precomputed :func:`modes_at_rest`."""
    nu_n, V = modes_at_rest(model) if rest is None else rest
    n = V.shape[0]
    Vinv = np.linalg.inv(V)
    eta, deta = Vinv @ X[:n], Vinv @ X[n:]
    energy = (nu_n[:, None] ** 2) * np.abs(eta) ** 2 + (nu**2) * np.abs(deta) ** 2
    energy = energy / np.maximum(energy.sum(axis=0, keepdims=True), 1e-300)
    idx = np.argmax(energy, axis=0)
    return idx, energy[idx, np.arange(len(idx))]


def natural_frequencies(model: LinearModel, nu: float = 0.0, gamma: float = 0.0) -> FrequencyResult:
    """Frequencies at speed ratio ``nu`` (>= 0), ascending, with whirl and damping ratio."""
    check_nu(nu, allow_zero=True)
    M, C, K = model.constant_physical(nu, gamma)
    s, vec = np.linalg.eig(_first_order(M, C, K))
    keep = s.imag > 0
    # a mode at or above critical damping has two real exponents instead of a conjugate
    # pair: it does not oscillate and has no nu_n, so it is listed apart (never dropped
    # silently); its undamped frequency is the geometric mean of the two
    real = np.sort(s[np.abs(s.imag) <= 1e-12 * np.maximum(1.0, np.abs(s))].real)
    overdamped = [{"exponents": [float(a), float(b)], "undamped_nu_n": float(np.sqrt(a * b))}
                  for a, b in zip(real[0::2], real[1::2])]
    s, vec = s[keep], vec[: M.shape[0], keep]
    order = np.argsort(s.imag)
    s, vec = s[order], vec[:, order]
    whirl = whirl_of(model, vec)
    return FrequencyResult(
        case=model.case.name,
        model=model.name,
        nu=float(nu),
        nu_n=s.imag,
        damping_ratio=-s.real / np.abs(s),
        whirl=whirl,
        extras={**({"terms": model.terms} if hasattr(model, "terms") else {}),
                **({"overdamped": overdamped} if overdamped else {})},
    )
