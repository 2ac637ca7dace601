"""The model registry (ujoint/models.py): every row is well formed, a user's model added
through the registry alone runs the command line's frequencies and floquet and the
``frequencies`` check of ``validate``, and no consumer spells a model's name."""

import ast
import json
import math
from pathlib import Path

import numpy as np
import pytest
from cli_inprocess import run_cli

from reduced_models import RigidLinear
from reduced_models.frequencies import natural_frequencies
from reduced_models.multipliers import multipliers
from ujoint import models
from ujoint.errors import InputError
from ujoint.options import UnknownOption

ROOT = Path(__file__).resolve().parents[1]


# ---- every row --------------------------------------------------------------------------
@pytest.mark.parametrize("name", models.names())
def test_each_row_builds_its_model_and_finds_it_again(name, lab):
    spec = models.get(name)
    m = models.make(name, lab)
    assert m.name == name and models.spec_of(m) is spec
    for flag, keyword in spec.flags.items():
        assert keyword in spec.options(), (name, flag)
    for analysis in spec.analyses:
        assert callable(spec.analysis(analysis))
    if spec.supports("simulate"):
        start = spec.start_state(m, 0.01, -0.02)
        assert len(start) == (2 if spec.multibody else 2 * m.n_dof)
    d, line = spec.validity_of(m)
    assert isinstance(d, dict) and line


@pytest.mark.parametrize("name", models.names("simulate"))
def test_the_start_mappings_put_the_bearing_end_where_the_angles_say(name, lab):
    """A run from bearing-end angles (gamma0, beta0) starts with the bearing end at
    U = l sin(beta0) cos(gamma0), V = -l sin(gamma0) (m; the paper's moving frame; the
    linear models to first order), in every model's own output."""
    from comparisons.runs import Run, simulate_run

    g0, b0 = 0.004, -0.006
    r = simulate_run(Run(models.make(name, lab), 0.06, 0.0, 0.02, (g0, b0)))
    u, v = r.outputs["U@1"][0], r.outputs["V@1"][0]
    assert u == pytest.approx(lab.length * math.sin(b0) * math.cos(g0), rel=2e-3)
    assert v == pytest.approx(-lab.length * math.sin(g0), rel=2e-3)


def test_the_reduced_engines_beside_the_default_are_the_engine_packages():
    from reduced_models.stability import DEFAULT_METHOD, METHODS

    for spec in models.MODELS.values():
        assert set(spec.methods) <= set(METHODS) - {DEFAULT_METHOD}, spec.name


def test_unknown_names_options_and_rows_are_refused(lab):
    with pytest.raises(InputError, match="unknown model 'wobbly'; choose from rigid-linear"):
        models.get("wobbly")
    with pytest.raises(UnknownOption, match="'term' .*did you mean 'terms'"):
        models.make(models.FLEXIBLE, lab, term=4)
    with pytest.raises(UnknownOption, match="'elements'"):
        models.make(models.EXUDYN_RIGID, lab, elements=8)  # the beam's, not the rigid shaft's
    with pytest.raises(InputError, match="not a multibody model"):
        models.make(models.FLEXIBLE, lab, family=models.MULTIBODY)
    with pytest.raises(ValueError, match="already registered"):
        models.register(models.ModelSpec(models.FE, models.REDUCED, RigidLinear, "twin"))
    with pytest.raises(ValueError, match="unknown analyses"):
        models.ModelSpec("x", models.REDUCED, RigidLinear, "x", analyses={"campbel": "a:b"})
    with pytest.raises(InputError, match="chart is not available for model exudyn-rigid"):
        models.get(models.EXUDYN_RIGID).analysis("chart")


# ---- a user's model, through the registry alone -------------------------------------------
class ToyRigid(RigidLinear):
    """A user's model: the rigid shaft under its own name."""

    name = "toy-rigid"


class ToyStiff(RigidLinear):
    """A user's model that is wrong on purpose: bearings 21 % stiffer, so every bearing
    frequency is 10 % high (nu_n ~ sqrt(k))."""

    name = "toy-stiff"

    def __init__(self, case, **options):
        super().__init__(case.replace(kx=1.21 * case.kx, ky=1.21 * case.ky), **options)


def _toy(name, factory):
    linear = models.get(models.RIGID_LINEAR)
    return models.ModelSpec(
        name, models.REDUCED, factory, "a user's rigid shaft",
        analyses={k: linear.analyses[k] for k in ("frequencies", "floquet")},
        methods=linear.methods, start=linear.start, validity=linear.validity,
        frequency_reference=(models.RIGID_LINEAR, 2, {}, {}))


@pytest.fixture
def toys():
    specs = [models.register(_toy("toy-rigid", ToyRigid)),
             models.register(_toy("toy-stiff", ToyStiff))]
    try:
        yield specs
    finally:
        for s in specs:
            models.unregister(s.name)
    assert "toy-rigid" not in models.all_names()


def test_a_toy_model_runs_frequencies_and_floquet_from_the_command_line(toys, lab):
    rigid = natural_frequencies(RigidLinear(lab)).nu_n
    code, out, err = run_cli("frequencies", "--model", "toy-stiff", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["model"] == "toy-stiff"
    # the closed form of the toy: nu_n scales as sqrt(k) (damping shifts it by < 1e-5)
    assert np.allclose(doc["nu_n"][:2], 1.1 * rigid[:2], rtol=1e-4)
    nu = round(float(rigid[0]), 6)  # a point near the first bearing frequency
    code, out, err = run_cli("floquet", "--model", "toy-rigid", "--nu", f"{nu:.6f}",
                             "--gamma", "0.0008", "--joint-deg", "0,0", "--json")
    assert code == 0, err
    direct = multipliers(RigidLinear(lab.replace(alpha0=0.0, delta0=0.0)), nu, 0.0008,
                         method="dop853")
    assert json.loads(out)["spectral_radius"] == pytest.approx(direct.spectral_radius, rel=1e-10)
    # the toy takes no flag it does not declare, and no analysis it lacks
    code, _, err = run_cli("frequencies", "--model", "toy-rigid", "--terms", "4")
    assert code == 2 and "--terms applies to flexible only, not --model toy-rigid" in err
    code, _, err = run_cli("zones", "--model", "toy-rigid", "--gamma", "0.0008", "--nu",
                           "0.06:0.07")
    assert code == 2 and "--model must be one of" in err


def test_a_toy_model_is_judged_by_the_frequencies_check(toys, lab, tmp_path):
    """The check compares every row with a frequency reference: the toy that is the rigid
    shaft passes, the one with stiffer bearings fails by its 10 %."""
    from comparisons.suite import run_check

    r = run_check("frequencies", lab, tmp_path, quick=True)
    by = {v.metric: v for v in r.verdicts if v.counts}
    for i in (1, 2):
        assert by[f"nu_n{i}: toy-rigid"].passed
        bad = by[f"nu_n{i}: toy-stiff"]
        assert not bad.passed and bad.reference_name == models.RIGID_LINEAR
        assert bad.deviation == pytest.approx(0.1, abs=1e-3)
    assert r.status == "fail"
    assert "toy-stiff" in r.metrics and (tmp_path / r.figure).exists()


# ---- no consumer spells a model's name ----------------------------------------------------
# where a model's name may be written: the registry, the command line's help, the tests
ALLOWED = ("ujoint/models.py", "ujoint/cli/parser.py")


def model_name_literals(path: Path, text: str | None = None) -> list:
    """(line, name) of every string constant of ``path`` that is a model's name (docstrings
    and prose that mention a model are not constants equal to its name)."""
    names = set(models.all_names(aliases=False))
    tree = ast.parse(path.read_text() if text is None else text)
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and n.value in names]


def _sources():
    for pkg in ("ujoint", "reduced_models", "multibody", "comparisons", "benchmarks", "examples"):
        for p in sorted((ROOT / pkg).rglob("*.py")):
            rel = p.relative_to(ROOT).as_posix()
            if rel not in ALLOWED and not p.name.startswith("test_"):
                yield rel, p


def test_no_model_name_literal_outside_the_registry():
    found = {rel: hits for rel, p in _sources() if (hits := model_name_literals(p))}
    assert not found, found


def test_the_literal_check_can_fail(tmp_path):
    p = tmp_path / "consumer.py"
    p.write_text('"""Docs may say exudyn-beam."""\nif label == "exudyn-beam":\n    pass\n'
                 'x = f"{k} exudyn-beam"\n')
    assert model_name_literals(p) == [(2, "exudyn-beam")]


def test_registry_rows_name_what_exists():
    """Every path a row names resolves (a renamed function fails here, not in a user's run)."""
    for spec in models.MODELS.values():
        for path in (spec.factory, spec.start, spec.validity, *spec.analyses.values()):
            if path is not None:
                assert callable(models.resolve(path)), (spec.name, path)
