"""Every public function that takes ``**options`` refuses a misspelled one (python-control's
kwargs test as the pattern): the test finds them all by inspection, so a new one that is
not listed here fails until it is shown to refuse."""

import importlib
import inspect
import pkgutil
import warnings

import pytest

from ujoint.options import IgnoredOptionWarning, UnknownOption

PACKAGES = ("ujoint", "reduced_models", "multibody", "comparisons")


def _with_var_keyword():
    found = set()
    for pkg in PACKAGES:
        p = importlib.import_module(pkg)
        mods = [p] + [importlib.import_module(f"{pkg}.{m.name}")
                      for m in pkgutil.walk_packages(p.__path__)
                      if not m.name.split(".")[-1].startswith("_")]
        for mod in mods:
            for name, obj in vars(mod).items():
                if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                    continue
                funcs = [(name, obj)] if inspect.isfunction(obj) else []
                if inspect.isclass(obj):
                    funcs = [(f"{name}.{m}", f) for m, f in vars(obj).items()
                             if inspect.isfunction(f) and not m.startswith("_")]
                for q, f in funcs:
                    if any(p.kind == p.VAR_KEYWORD
                           for p in inspect.signature(f).parameters.values()):
                        found.add(f"{mod.__name__}.{q}")
    return found


def _calls():
    """name -> a call with one misspelled option (each the nearest real one, one typo off)."""
    import numpy as np

    from comparisons import design, section6
    from comparisons import verdicts as V
    from multibody import driveline as mbd
    from multibody import floquet as mbf
    from multibody import make_model as mb_make
    from multibody.simulate import default_settings
    from reduced_models import RigidLinear, steady
    from reduced_models import make_model as rm_make
    from reduced_models import stability as st
    from reduced_models import torsion_exact as tex
    from reduced_models.multipliers import multipliers
    from ujoint import config, models
    from ujoint import continuation as cont
    from ujoint.cases import load_case
    from ujoint.driveline_case import load_driveline
    from ujoint.rows import ZoneInterval

    lab = load_case("lab")

    def rigid():
        return RigidLinear(lab)

    def exudyn():
        return mb_make("exudyn-rigid", lab)

    def ctx():
        with config.settings(wokers=1):
            pass

    return {
        "reduced_models.stability.floquet":
            lambda: st.floquet(rigid(), 0.06, 0.0008, method="hill", h_omgea=0.1),
        "reduced_models.stability.floquet_sweep":
            lambda: st.floquet_sweep(rigid(), [0.06], [0.0008], h_omgea=0.1),
        "reduced_models.stability.chart":
            lambda: st.chart(rigid(), [0.05, 0.06], [0.0, 0.0008], n_chek=0),
        "reduced_models.stability.zones":
            lambda: st.zones(rigid(), 0.0008, 0.05, 0.06, liouvile_tol=None),
        "comparisons.section6.zones":
            lambda: section6.zones(rigid(), 0.0008, 0.05, 0.06, max_step=1),
        "reduced_models.multipliers.multipliers":
            lambda: multipliers(rigid(), 0.06, 0.0008, max_step=1),
        "reduced_models.make_model":
            lambda: rm_make("rigid-linear", lab, speed_ration="exact"),
        "multibody.make_model": lambda: mb_make("exudyn-rigid", lab, ramp_revolution=0.1),
        "ujoint.models.make": lambda: models.make("flexible", lab, term=4),
        "ujoint.continuation.switch_branch": lambda: cont.switch_branch(
            cont.MapProblem(lambda X, p: -X, 1), cont.Point(0.0, np.zeros(1), np.array([-1.0]),
                                                             np.zeros(2)), 1.0, max_point=3),
        "reduced_models.steady.doubled_branch": lambda: steady.doubled_branch(
            rigid(), None, 0, 1.0, max_point=3),
        "ujoint.rows.Row.replace":
            lambda: ZoneInterval(nu_lo=0.1, nu_hi=0.2, width_rpm=1.0, label="x").replace(lable="y"),
        "multibody.simulate.default_settings":
            lambda: default_settings(exudyn(), 0.06, steps_per_revs=64),
        "multibody.floquet.period_maps":
            lambda: mbf.period_maps(exudyn(), [(0.06, 0.0)], perturbaton=1e-5),
        "multibody.floquet.period_maps_of":
            lambda: mbf.period_maps_of([(exudyn(), 0.06, 0.0)], perturbaton=1e-5),
        "multibody.floquet.stability_lines":
            lambda: mbf.stability_lines(exudyn(), [0.06], [0.0], perturbaton=1e-5),
        "multibody.floquet.zone_edge":
            lambda: mbf.zone_edge(exudyn(), 0.0, 0.06, 0.05, perturbaton=1e-5),
        "multibody.floquet.zones":
            lambda: mbf.zones(exudyn(), 0.0, 0.05, 0.06, perturbaton=1e-5),
        "multibody.driveline.zones": lambda: mbd.zones(
            mbd.ExudynTorsion(load_driveline("propshaft-z")), 0.0, 1.0, 2.0, perturbaton=1e-5),
        "reduced_models.torsion_exact.multipliers": lambda: tex.multipliers(
            tex.TorsionExact(load_driveline("propshaft-z")), 1.0, 0.0, max_step=1),
        "reduced_models.torsion_exact.zones": lambda: tex.zones(
            tex.TorsionExact(load_driveline("propshaft-z")), 0.0, 1.0, 2.0, max_step=1),
        "ujoint.config.configure": lambda: config.configure(wokers=1),
        # forwards its options to the analysis, which refuses them before any work
        "comparisons.design.with_hill":
            lambda: design.with_hill(st.zones, rigid(), 0.0008, 0.05, 0.06, n_chek=0),
        "ujoint.config.settings": ctx,
        "ujoint.case.Case.replace": lambda: lab.replace(alpha=0.1),
        "ujoint.case.Case.with_idealization":
            lambda: lab.with_idealization(load_lw="constant"),
        "comparisons.verdicts.rel": lambda: V.rel("m", 1.0, 1.0, 0.1, unt="/rev"),
        "comparisons.verdicts.absolute": lambda: V.absolute("m", 1.0, 1.0, 0.1, beside_=True),
        "comparisons.verdicts.at_most": lambda: V.at_most("m", 1.0, 2.0, count=False),
        "comparisons.verdicts.at_least": lambda: V.at_least("m", 1.0, 0.0, failur="x"),
        "comparisons.verdicts.same_sign": lambda: V.same_sign("m", 1.0, 1.0, unitt=""),
    }


CALLS = _calls()


def test_every_options_function_is_listed():
    """A public ``**options`` function not in the table fails here until it is added."""
    assert _with_var_keyword() == set(CALLS)


@pytest.mark.parametrize("name", sorted(CALLS))
def test_a_misspelled_option_is_refused(name):
    """Refused before any work, as an UnknownOption (an InputError and a TypeError) naming
    the option; ``with_idealization`` names the [idealization] field its own way."""
    from ujoint.errors import InputError

    expected = InputError if name.endswith("with_idealization") else UnknownOption
    with pytest.raises(expected) as exc:
        CALLS[name]()
    msg = str(exc.value)
    assert "unknown" in msg
    assert any(f"'{w}'" in msg for w in ("h_omgea", "n_chek", "liouvile_tol", "max_step",
                                         "speed_ration", "ramp_revolution", "steps_per_revs",
                                         "perturbaton", "wokers", "alpha", "load_lw", "unt",
                                         "beside_", "count", "failur", "unitt", "term",
                                         "lable", "max_point")), msg


def test_the_suggestion_and_the_list():
    from reduced_models import RigidLinear
    from reduced_models.stability import floquet
    from ujoint.cases import load_case

    with pytest.raises(UnknownOption, match=r"'h_omgea' \(did you mean 'h_omega'\?\).*"
                                             r"it takes .*min_steps"):
        floquet(RigidLinear(load_case("lab")), 0.06, 0.0008, h_omgea=0.1)


def test_another_methods_option_is_dropped_with_a_warning():
    """Methods are interchangeable: an option that exists for another Floquet method is
    ignored with a warning (not refused), and the result is that method's."""
    import numpy as np

    from reduced_models import RigidLinear
    from reduced_models.stability import floquet
    from ujoint.cases import load_case

    m = RigidLinear(load_case("lab"))
    with pytest.warns(IgnoredOptionWarning, match="h_omega"):
        a = floquet(m, 0.06, 0.0008, method="hill", h_omega=0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        b = floquet(m, 0.06, 0.0008, method="hill")
    assert np.allclose(a.spectral_radius, b.spectral_radius)
