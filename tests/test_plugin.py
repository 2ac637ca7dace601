"""The pytest plugin that comes with the package, run in a pytest of its own (pytester)."""

import pytest

pytest_plugins = ["pytester"]

CHECK = """
from comparisons.testing import assert_frequencies

def test_rigid_models(ujoint_case):
    assert_frequencies(ujoint_case, "exudyn-rigid", "rigid-linear", modes=2, rtol=1e-12)
"""


def test_a_bad_case_is_one_line(pytester):
    bad = pytester.makefile(".toml", mine="name = 'x'\ndescription = 'x'\n[shaft]\nlength = -1\n")
    pytester.makepyfile(test_it="def test_a(ujoint_case):\n    pass\n")
    r = pytester.runpytest_subprocess("--ujoint-case", str(bad), "-p", "no:cacheprovider")
    assert r.ret == pytest.ExitCode.USAGE_ERROR
    err = [line for line in r.stderr.lines if line.strip()]
    assert len(err) == 1 and err[0].startswith("ERROR: --ujoint-case:") and "mine.toml" in err[0], err
    assert "Traceback" not in r.stdout.str() + r.stderr.str()


def test_without_a_case_it_says_which_it_uses(pytester):
    pytester.makepyfile(test_it="def test_a(ujoint_case):\n    assert ujoint_case.name == 'laboratory'\n")
    r = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    r.assert_outcomes(passed=1)
    assert any("built-in laboratory case" in line for line in r.stdout.lines)


def test_an_assertion_shows_the_verdict_not_the_helpers(pytester):
    pytester.makepyfile(test_it=CHECK)
    r = pytester.runpytest_subprocess("-p", "no:cacheprovider", "--ujoint-case", "lab")
    r.assert_outcomes(failed=1)
    out = r.stdout.str()
    # the verdict: metric, the two values, the tolerance
    assert "exudyn-rigid" in out and "rigid-linear" in out and "tolerance" in out, out
    assert "_fail_unless" not in out and "def assert_frequencies" not in out, out
