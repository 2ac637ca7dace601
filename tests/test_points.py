"""The points the checks choose (comparisons/points.py), against physics they must obey."""

import numpy as np
import pytest
from test_fe import eq34_roots

from comparisons.points import bending_grid, plane_mode, resonance_speed
from reduced_models import FlexibleLinear
from reduced_models.frequencies import natural_frequencies
from ujoint.cases import load_case


@pytest.mark.parametrize("name", ["lab", "automotive", "examples/tube.toml"])
def test_the_x_plane_mode_is_the_one_on_the_x_spring(name):
    """Within a bending pair the mode on the stiffer bearing spring is the higher; on the
    tube example (springs 3e5 / 1.5e5 N/m, the pair 6 % apart) each plane's mode is the
    pinned-spring beam of its own spring (eq 34's second root, within the flexible model's
    rotary inertia, 1 %)."""
    c = load_case(name)
    f = FlexibleLinear(c, 3)
    nu = natural_frequencies(f).nu_n
    kx, ky = plane_mode(f, 1, "x"), plane_mode(f, 1, "y")
    assert kx != ky and (nu[kx] > nu[ky]) == (c.kx > c.ky)
    if name.startswith("examples"):
        for k, K in ((kx, c.kx), (ky, c.ky)):
            H = eq34_roots(K * c.length**3 / c.bending_stiffness, 2)[1]
            assert nu[k] == pytest.approx((H / np.pi) ** 2, rel=0.01)


def test_the_bending_grid_brackets_the_x_plane_resonance():
    """The sweep that watches U at mid-span is centred on 2 nu = nu_n of the x-plane mode
    (the tube's: 0.88; centred on its y-plane mode's 0.83, a +-1.2 % grid left the peak
    outside) and spans +-2.5 damping ratios of that mode."""
    f = FlexibleLinear(load_case("examples/tube.toml"), 3)
    grid = bending_grid(f)
    centre = resonance_speed(f, plane_mode(f, 1, "x"))
    assert grid[len(grid) // 2] == pytest.approx(centre, rel=1e-12)
    zeta = natural_frequencies(f, centre).damping_ratio[plane_mode(f, 1, "x")]
    assert grid[-1] / centre - 1 >= 2.5 * zeta - 1e-12  # half-power width is 2 zeta
