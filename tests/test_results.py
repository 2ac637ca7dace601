"""The one result protocol (ujoint.results.Result): every analysis result goes to strict
JSON and to .npz and comes back field for field (non-finite values, complex numbers,
tuples, None included); ujoint.results.load dispatches on the file's type; a bad file is
one InputError naming the file and the field."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import numpy.testing as npt
import pytest

from multibody.simulate import MultibodyResult
from reduced_models import RigidLinear
from reduced_models.campbell import CampbellResult, campbell
from reduced_models.floquet import FloquetResult
from reduced_models.flutter import FlutterResult, PairFlutterResult, flutter_boundary, pair_flutter_boundary
from reduced_models.frequencies import natural_frequencies
from reduced_models.multipliers import multipliers
from reduced_models.response import simulate
from reduced_models.stability import ChartResult, ZonesResult, chart, floquet, zones
from ujoint import config, results
from ujoint.errors import InputError
from ujoint.results import SCHEMA, FrequencyResult, MultiplierResult, ResponseResult, Result

INF, NAN = float("inf"), float("nan")


def _multibody():
    """A constructed MultibodyResult (no Exudyn run), with awkward settings and raw data."""
    tau = np.linspace(0.0, 4 * np.pi, 9)
    outputs = {"gamma": 1e-3 * np.sin(tau), "beta": 1e-3 * np.cos(tau), "U@0.5": 1e-4 * tau,
               "spin": 1.0 + 0.01 * np.sin(2 * tau), "torque": np.full(9, 2.5),
               "nodes_u": np.arange(27.0).reshape(3, 9)}
    x = np.vstack([outputs[k] for k in ("gamma", "beta", "U@0.5", "spin", "torque")])
    settings = {"steps_per_rev": 256, "sparse": True, "load_type": None, "wall_seconds": 1.5,
                "bound": -INF, "ratio": NAN, "z": complex(INF, NAN), "pair": (1, 2.5),
                "nested": {"__float__": 3}, "flags": [True, None, "x"]}
    raw = {"end": np.column_stack([tau, tau, 2 * tau, 3 * tau]),
           "c": np.array([1 + 2j, complex(INF, NAN), -0.5j]),
           "n": np.array([1, -2, 3], dtype=np.int32), "ok": np.array([True, False]),
           "s": np.array(["a", "bc"])}
    return MultibodyResult(case="laboratory", model="exudyn-beam", nu=0.0605, gamma=0.0002,
                           tau=tau, x=x, outputs=outputs, settings=settings, raw=raw)


@pytest.fixture(scope="module")
def made(lab):
    """One small real result of every class (rigid model of the lab case, in this process)."""
    m = RigidLinear(lab)
    with config.settings(workers=1, cache=False, progress=False):
        ch = chart(m, np.linspace(0.05, 0.08, 8), np.linspace(0.0, 0.001, 4))
        fl = flutter_boundary(m, [0.05, 0.1, 0.2], gamma_max=0.01)
        out = {
            "ResponseResult": simulate(m, 0.1, 0.0, 2, np.array([1e-3, 0.0, 0.0, 0.0])),
            "MultibodyResult": _multibody(),
            "FrequencyResult": natural_frequencies(m, 0.05),
            "FrequencyResult-extras": dataclasses.replace(
                natural_frequencies(m, 0.0), nu_n=np.array([0.067, NAN]),
                extras={"kind": ["x-plane", "y-plane"], "torsion_nu_n": None, "axial": INF}),
            "MultiplierResult": multipliers(m, 0.067, 0.0008),
            "MultiplierResult-hill": multipliers(m, 0.067, 0.0008, method="hill"),
            "ChartResult": ch,
            "ZonesResult": zones(m, 0.0008, 0.05, 0.08, n_scan=41),
            "FlutterResult": dataclasses.replace(fl, gamma_f=np.array([INF, fl.gamma_f[1], INF])),
            "PairFlutterResult": dataclasses.replace(
                pair_flutter_boundary(m, [0.05, 0.1], gamma_max=0.01),
                pair_nu_n=np.array([[0.0666, 0.12], [1.56, NAN]]),
                gamma_f=np.array([[0.005, INF], [0.004, INF]])),
            "CampbellResult": campbell(m, [0.01, 0.05, 0.1]),
            "FloquetResult": floquet(m, [0.06, 0.07], 0.0008, keep_matrices=True),
            "FloquetResult-plain": floquet(m, [0.06, 0.07], 0.0008),
        }
    return out


CLASSES = [ResponseResult, MultibodyResult, FrequencyResult, MultiplierResult, ChartResult,
           ZonesResult, FlutterResult, PairFlutterResult, CampbellResult, FloquetResult]
NAMES = ["ResponseResult", "MultibodyResult", "FrequencyResult", "FrequencyResult-extras",
         "MultiplierResult", "MultiplierResult-hill", "ChartResult", "ZonesResult",
         "FlutterResult", "PairFlutterResult", "CampbellResult", "FloquetResult",
         "FloquetResult-plain"]


def _same(a, b, where):
    """Equal in value and in kind (arrays: dtype and shape; tuples stay tuples; NaN == NaN)."""
    a = a.item() if isinstance(a, np.generic) else a
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray), where
        assert (a.dtype, a.shape) == (b.dtype, b.shape), where
        npt.assert_array_equal(a, b, err_msg=where)
    elif isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), where
        for k in a:
            _same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, (list, tuple)):
        assert type(a) is type(b) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{where}[{i}]")
    else:
        assert type(a) is type(b) or {type(a), type(b)} <= {int, float}, where
        npt.assert_equal(b, a, err_msg=where)


def _same_result(r, back):
    assert type(back) is type(r)
    for f in dataclasses.fields(r):
        _same(getattr(r, f.name), getattr(back, f.name), f"{type(r).__name__}.{f.name}")


def test_every_result_class_is_covered(made):
    assert {type(r) for r in made.values()} == set(CLASSES)
    assert all(issubclass(c, Result) for c in CLASSES)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_round_trip(made, name, suffix, tmp_path):
    r = made[name]
    path = r.save(tmp_path / f"r{suffix}")
    assert path.exists() and not list(tmp_path.glob(".tmp-*"))
    _same_result(r, type(r).load(path))
    _same_result(r, results.load(path))  # the generic load, by the file's type
    _same_result(r, Result.load(path))


@pytest.mark.parametrize("name", NAMES)
def test_to_dict_is_strict_json_and_from_dict_inverts_it(made, name):
    r = made[name]
    d = r.to_dict()
    assert d["type"] == type(r).__name__ and d["schema"] == SCHEMA
    assert d["module"] == type(r).__module__
    text = json.dumps(d, allow_nan=False)
    _same_result(r, type(r).from_dict(json.loads(text)))


def test_summary_keys_are_kept(made):
    """The keys the CLI's --json output and the docs name are still there."""
    keys = {
        "FrequencyResult": {"case", "model", "nu", "nu_n", "damping_ratio", "whirl"},
        "MultiplierResult": {"case", "model", "nu", "gamma", "spectral_radius",
                             "error_estimate", "liouville_error", "settings", "multipliers"},
        "ChartResult": {"case", "model", "nu", "gamma", "unstable_fraction",
                        "max_spectral_radius", "error_estimate", "liouville_max", "steps_max",
                        "labels"},
        "ZonesResult": {"case", "model", "gamma", "nu_range", "scan_step", "intervals"},
        "FlutterResult": {"case", "model", "nu", "gamma_f"},
        "PairFlutterResult": {"case", "model", "nu", "pair_nu_n", "gamma_f"},
    }
    for name, want in keys.items():
        assert want <= set(made[name].to_dict()), name
    d = made["FrequencyResult-extras"].to_dict()
    assert d["kind"] == ["x-plane", "y-plane"] and d["axial"] is None and d["nu_n"][1] is None
    assert made["FlutterResult"].to_dict()["gamma_f"][0] is None  # inf: no flutter
    assert made["PairFlutterResult"].to_dict()["pair_nu_n"][1][1] is None
    rows = made["MultiplierResult-hill"].to_dict()["multipliers"]
    assert all(row["mode_index"] is None and row["mode_nu_n"] is None for row in rows)
    ch = made["ChartResult"].to_dict()
    assert ch["nu"] == [0.05, 0.08, 8] and ch["labels"][0]["label"] == "nu1/1"


def test_npz_keeps_its_entries(made, tmp_path):
    """Files written before the protocol had these entries; scripts read them."""
    with np.load(made["ChartResult"].save(tmp_path / "c.npz")) as z:
        assert {"nu", "gamma", "spectral_radius", "growth_per_revolution", "error_estimate",
                "liouville_max", "case", "model"} <= set(z.files)
        assert str(z["case"]) == "laboratory"
    with np.load(made["MultibodyResult"].save(tmp_path / "m.npz")) as z:
        assert {"tau", "x", "out_gamma", "out_U@0.5", "out_spin", "out_torque", "case",
                "nu"} <= set(z.files)
    for name, want in (("FlutterResult", {"nu", "gamma_f", "case", "model"}),
                       ("CampbellResult", {"nu", "nu_n", "forward", "case", "model"})):
        with np.load(made[name].save(tmp_path / f"{name}.npz")) as z:
            assert want <= set(z.files), name


def test_file_object_gets_the_npz_bytes(made, tmp_path):
    """ujoint.paths.npz_bytes(result.save), as the CLI writes its files."""
    from ujoint.paths import npz_bytes

    path = tmp_path / "f.npz"
    path.write_bytes(npz_bytes(made["FlutterResult"].save))
    _same_result(made["FlutterResult"], results.load(path))


def test_chart_names_its_case_and_carries_what_its_plot_needs(made, lab, tmp_path):
    ch = made["ChartResult"]
    assert ch.case == lab.name
    assert (ch.nu_box, ch.gamma_box) == (lab.nu_max, lab.gamma_max)
    assert ch.rpm_per_nu == pytest.approx(lab.rpm(1.0))
    assert ch.torque_per_gamma == pytest.approx(lab.torque(1.0))
    ax = ChartResult.load(ch.save(tmp_path / "c.json")).plot()  # no Case needed
    assert lab.name in ax.get_title()
    import matplotlib.pyplot as plt

    plt.close(ax.figure)


@pytest.mark.parametrize("name", ["FrequencyResult", "MultiplierResult", "MultiplierResult-hill",
                                  "ZonesResult", "PairFlutterResult", "FlutterResult",
                                  "CampbellResult", "ResponseResult"])
def test_plots(made, name):
    import matplotlib.pyplot as plt

    ax = made[name].plot()
    assert ax.has_data()
    plt.close(ax.figure)


def test_generic_load_names_the_module_of_a_class_not_imported(made, tmp_path):
    path = made["ChartResult"].save(tmp_path / "c.json")
    code = ("import sys\nfrom ujoint.results import load\nfrom ujoint.errors import InputError\n"
            "assert 'reduced_models' not in sys.modules\n"
            f"try:\n    load({str(path)!r})\nexcept InputError as exc:\n    print(exc)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    assert "ChartResult" in out.stdout and "import reduced_models.stability" in out.stdout
    assert str(path) in out.stdout


def _doc(made, tmp_path, name="FlutterResult"):
    return json.loads(made[name].save(tmp_path / "good.json").read_text())


def _write(tmp_path, doc, name="bad.json"):
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def test_bad_files(made, tmp_path):
    def fails(path, *words, cls=Result):
        with pytest.raises(InputError) as info:
            cls.load(path)
        text = str(info.value)
        assert str(path) in text, text
        for w in words:
            assert w in text, text

    fails(tmp_path / "missing.json", "no such result file")
    doc = _doc(made, tmp_path)
    fails(_write(tmp_path, {**doc, "schema": "ujoint.result/0"}), "'schema'", "ujoint.result/1")
    fails(_write(tmp_path, {k: v for k, v in doc.items() if k != "type"}), "'type'")
    fails(_write(tmp_path, {**doc, "type": "NoSuchResult", "module": "somewhere.else"}),
          "NoSuchResult", "import somewhere.else")
    fails(_write(tmp_path, doc), "'type'", "FlutterResult", "not a ChartResult", cls=ChartResult)
    fields = {k: v for k, v in doc["fields"].items() if k != "gamma_f"}
    fails(_write(tmp_path, {**doc, "fields": fields}), "'fields.gamma_f'", "missing")
    fails(_write(tmp_path, {**doc, "fields": {**doc["fields"], "extra": 1}}), "'fields.extra'")
    fails(_write(tmp_path, {**doc, "fields": {**doc["fields"], "nu": "fast"}}), "'fields.nu'",
          "ndarray")
    fails(_write(tmp_path, {**doc, "fields": {**doc["fields"], "gamma_f": {"__float__": "big"}}}),
          "'fields.gamma_f'")
    fails(_write(tmp_path, {**doc, "fields": {**doc["fields"], "nu": {"__npz__": "nu"}}}),
          "'fields.nu'", ".npz")
    fails(_write(tmp_path, [1, 2]), "not a ujoint result")
    bad = tmp_path / "broken.json"
    bad.write_text("{not json")
    fails(bad, "not a readable result file")
    legacy = tmp_path / "legacy.npz"
    np.savez(legacy, nu=np.ones(3), case="laboratory")
    fails(legacy, "'__result__'", "missing")
    notzip = tmp_path / "notzip.npz"
    notzip.write_bytes(b"hello")
    fails(notzip, "not a readable result file")
    other = tmp_path / "r.txt"
    other.write_text("{}")
    fails(other, ".json or .npz")
    with pytest.raises(InputError, match=r"r\.csv.*\.json or \.npz"):
        made["FlutterResult"].save(tmp_path / "r.csv")
    # an npz whose array entry is gone: named by its field and entry
    path = made["FlutterResult"].save(tmp_path / "f.npz")
    with np.load(path) as z:
        entries = {k: z[k] for k in z.files if k != "gamma_f"}
    np.savez(path, **entries)
    fails(path, "'fields.gamma_f'", "'gamma_f'")
