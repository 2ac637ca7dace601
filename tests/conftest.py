import pytest

from ujoint.cases import load_case


@pytest.fixture(scope="session")
def lab():
    return load_case("lab")


@pytest.fixture(scope="session")
def automotive():
    return load_case("automotive")
