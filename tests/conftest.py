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


# The compiled (numba) kernels, built once before the xdist workers start: on a fresh
# install each worker (and every CLI subprocess started before the cache is written) would
# compile the same kernels again, about 35 s of both cores. Two processes, one per core, of
# about equal compile time: the decoupled engine's decoupling kernel (the largest) and its
# real-block integrator; its clustering and complex-block kernels, the exact joint's and
# the fixed-step monodromy's (and matplotlib's font cache, built on a fresh machine's first
# import). Each kernel is called with arrays of the engine's types: compiling is the point,
# the dummy call's answer is not used.
# (the integrator's tableau is the engine's own, so one step has its stage count)
_KERNEL = ("import numpy as np; from reduced_models import _decoupled_kernel as K; "
           "from reduced_models._tableau import A, B; z = np.zeros; n = A.shape[0]; ")
_WARM = (
    _KERNEL + "K.decouple_kernel(z((1, 4, 2, 2)), z((1, 2), np.int64), 1, "
    "np.arange(2), 1.0, 0); K.nodes_kernel(z((1, n, 1, 1)), 1, 1.0, A, B)",
    _KERNEL + "import matplotlib.pyplot; "
    "K.cluster_kernel(z((1, 4, 2, 2)), 1, z((1, 2), complex), 1.0, 1); "
    "K.nodes_kernel(z((1, n, 1, 1), complex), 1, 1.0, A, B); "
    "from ujoint.cases import load_case; from reduced_models import RigidLinear; "
    "from reduced_models.hooke_exact import RigidExactHooke; "
    "from reduced_models.orbit import orbit_multipliers; "
    "from reduced_models.stability import floquet; lab = load_case('lab'); "
    "floquet(RigidLinear(lab), [0.05], [2e-4], method='dop853'); "
    "orbit_multipliers(RigidExactHooke(lab), 0.0669, 0.0008)",
)


def pytest_sessionstart(session):
    if os.environ.get("PYTEST_XDIST_WORKER") or not getattr(session.config.option,
                                                            "numprocesses", None):
        return
    import subprocess
    import sys

    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL) for code in _WARM]
    for proc in procs:  # a failure here is left to the tests, which say what failed
        proc.wait()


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
