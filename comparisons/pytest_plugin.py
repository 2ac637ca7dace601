"""pytest plugin (entry point ``ujoint``): run cross-model tests on your own case files.

Options: ``--ujoint-case PATH`` (repeatable; a TOML file or a built-in name), or the ini
setting ``ujoint_cases`` (a list, paths relative to the ini file's folder). The fixture
``ujoint_case`` is parametrized over them (one test per case, its id the case's name); with
neither given it is the built-in laboratory case. See :mod:`comparisons.testing`.
"""

from __future__ import annotations

from pathlib import Path


def pytest_addoption(parser):
    group = parser.getgroup("ujoint", "cross-model checks on your own cases")
    group.addoption("--ujoint-case", action="append", default=[], metavar="PATH",
                    help="case file (TOML) or built-in name for the ujoint_case fixture "
                         "(repeatable)")
    parser.addini("ujoint_cases", "case files for the ujoint_case fixture", type="linelist",
                  default=[])


def pytest_configure(config):
    # the tier of examples/test_my_driveline.py's two-minute test, known in a user's suite too
    config.addinivalue_line("markers", "slow: a long cross-model check; deselect with -m 'not slow'")
    config._ujoint_specs = _specs(config)
    config._ujoint_cases = None  # loaded when a test asks for ujoint_case


def _specs(config):
    given = list(config.getoption("ujoint_case") or [])
    if given:
        return given
    root = Path(str(config.inipath)).parent if config.inipath else Path.cwd()
    ini = [str(root / p) if not Path(p).is_absolute() and (root / p).exists() else p
           for p in config.getini("ujoint_cases")]
    return ini or ["lab"]


def _cases(config):
    """The cases, loaded once; a bad one is a usage error of one line naming the file and
    the field (pytest prints ``ERROR: --ujoint-case: ...`` and exits 4, no traceback)."""
    if config._ujoint_cases is None:
        from ujoint.cases import load_case
        from ujoint.errors import UjointError

        cases = []
        for spec in config._ujoint_specs:
            try:
                cases.append(load_case(spec))
            except UjointError as exc:
                raise _usage(exc) from None
        config._ujoint_cases = cases
    return config._ujoint_cases


def pytest_report_header(config):
    specs = config._ujoint_specs
    if config.getoption("ujoint_case"):
        return f"ujoint_case: {', '.join(specs)} (--ujoint-case)"
    if specs == ["lab"]:
        return ("ujoint_case: the built-in laboratory case 'lab' (no --ujoint-case given and no "
                "ujoint_cases ini setting; pass --ujoint-case PATH for your own)")
    return f"ujoint_case: {', '.join(specs)} (the ujoint_cases ini setting)"


def pytest_collection(session):
    # a bad case fails before any test runs, in one line
    if session.config._ujoint_specs:
        _cases(session.config)


def pytest_generate_tests(metafunc):
    if "ujoint_case" not in metafunc.fixturenames:
        return
    cases = _cases(metafunc.config)
    metafunc.parametrize("ujoint_case", cases, ids=[c.name for c in cases], scope="session")


def _usage(exc):
    import pytest

    return pytest.UsageError(f"--ujoint-case: {exc}")
