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
