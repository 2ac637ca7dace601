"""Where the multibody beam describes the shaft: elements per half-wavelength.

The geometrically exact beam's bending frequencies converge as h^4 (docs/multibody.md's mesh
study on the laboratory shaft: the second bending pair 5 % high at 16 elements, 0.3 % at 32,
i.e. at 7.1 and 14.2 elements per half-wavelength of its pinned-free shape). So the mesh error
of bending pair n at E elements is about ``MESH_ERROR_AT_REFERENCE (REFERENCE_PER_HALF_WAVE /
(E / (n + 1/4)))^4``, and a pair is resolved when that is below :data:`MESH_TOLERANCE` (1 %:
10.6 elements per half-wavelength). Shear and rotary inertia are in the element (Timoshenko).
"""

from __future__ import annotations

MESH_ERROR_AT_REFERENCE = 0.05
REFERENCE_PER_HALF_WAVE = 16 / 2.25
MESH_TOLERANCE = 0.01


def per_half_wave(elements: int, pair: int) -> float:
    """Elements per half-wavelength of bending pair ``pair`` (1, 2, ...)."""
    return elements / (pair + 0.25)


def mesh_error(elements: int, pair: int) -> float:
    """Estimated relative frequency error of bending pair ``pair`` at ``elements``."""
    return MESH_ERROR_AT_REFERENCE * (REFERENCE_PER_HALF_WAVE / per_half_wave(elements, pair)) ** 4


def resolved_pairs(elements: int, up_to: int) -> list[int]:
    """The bending pairs 1..up_to that the mesh resolves (error under MESH_TOLERANCE)."""
    return [n for n in range(1, up_to + 1) if mesh_error(elements, n) <= MESH_TOLERANCE]


def describe(elements: int, up_to: int) -> tuple[bool, str]:
    """(every pair 1..up_to resolved, one line with the number that decides)."""
    worst = max(range(1, up_to + 1), key=lambda n: mesh_error(elements, n)) if up_to else None
    if worst is None:
        return True, f"{elements} elements (no bending pair asked for)"
    e = mesh_error(elements, worst)
    ok = e <= MESH_TOLERANCE
    text = (f"{elements} elements: {per_half_wave(elements, worst):.3g} per half-wavelength of "
            f"bending pair {worst}, mesh error ~{100 * e:.2g} % (limit {100 * MESH_TOLERANCE:g} %"
            f" at {REFERENCE_PER_HALF_WAVE * (MESH_ERROR_AT_REFERENCE / MESH_TOLERANCE) ** 0.25:.3g}"
            " per half-wavelength)")
    if not ok:
        text += "; raise --elements"
    return ok, text


def describe_model(model, pairs=None) -> tuple[dict, str]:
    """(dict, line) of :func:`describe` for a beam model resolving ``pairs`` bending pairs
    (default 2)."""
    ok, text = describe(model.elements, 2 if pairs is None else pairs)
    return {"model": model.name, "valid": ok, "reason": text}, text
