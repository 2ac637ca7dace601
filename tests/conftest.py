import os
import tempfile

import pytest

from ujoint.cases import load_case

# Tests (and the ujoint subprocesses they start) use a private cache and no user config,
# so a developer's cache or scheduler setting never changes what the tests see.
_SANDBOX = tempfile.mkdtemp(prefix="ujoint-tests-")
os.environ["UJOINT_CACHE_DIR"] = os.path.join(_SANDBOX, "cache")
os.environ["XDG_CONFIG_HOME"] = os.path.join(_SANDBOX, "config")
os.environ.pop("UJOINT_CONFIG", None)

# Under pytest-xdist the workers already fill the cores: a sweep inside a test runs in the
# test's own process (no pool of its own to spawn). Tests of the pools set workers explicitly.
if os.environ.get("PYTEST_XDIST_WORKER"):
    from ujoint import config as _config

    _config.configure(workers=1)


@pytest.fixture(scope="session")
def lab():
    return load_case("lab")


@pytest.fixture(scope="session")
def automotive():
    return load_case("automotive")


@pytest.fixture(scope="session")
def mb_lab(lab):
    """The laboratory machine under the idealization the multibody tests measure: a
    prescribed load torque T0 / p2 of the undeflected joint (a law the beam implements, unlike
    the paper's driving-torque law), bearing springs along the fixed axes (a physical bearing,
    and Exudyn's eigenvalue solver linearizes it), elastic torsion (the beam as it is)."""
    return lab.with_idealization(load_law="nominal-power", bearing="fixed-axes",
                                 torsion="elastic")


@pytest.fixture(scope="session")
def mb_automotive(automotive):
    """The automotive tube under the multibody tests' idealization (see ``mb_lab``)."""
    return automotive.with_idealization(load_law="nominal-power", bearing="fixed-axes",
                                        torsion="elastic")
