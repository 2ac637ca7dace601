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
