"""Cross-model tests a user copies into their own suite.

Run on your own case files with the plugin that comes with ujoint:

    pytest examples/test_my_driveline.py --ujoint-case path/to/my_shaft.toml

Every test runs once per case given (default here: the ``ujoint_cases`` ini setting of
pyproject.toml, examples/my_driveline.toml). The points come from the case itself (its
natural frequencies and zones); nothing here knows the paper's numbers.
"""

import pytest

from comparisons.points import growth_gamma, growth_points
from comparisons.testing import assert_check, assert_frequencies, assert_growth


def test_rigid_models_have_the_same_frequencies(ujoint_case):
    assert_frequencies(ujoint_case, "exudyn-rigid", "rigid-linear", modes=2, rtol=1e-3)


def test_beam_and_galerkin_bending_modes_agree(ujoint_case):
    assert_frequencies(ujoint_case, "exudyn-beam", "flexible", modes=4, rtol=0.01)


def test_exudyn_grows_at_the_floquet_rate_in_the_first_zone(ujoint_case):
    gamma = growth_gamma(ujoint_case)
    (nu, *_) = growth_points(ujoint_case, gamma).values()
    assert_growth(ujoint_case, nu, gamma, model="exudyn-rigid", rtol=0.05)


@pytest.mark.slow  # two minutes per case: run with pytest -m slow
def test_zone_edges_of_the_multibody_model(ujoint_case, tmp_path):
    assert_check("zone-edge", ujoint_case, out=tmp_path)
