"""The ujoint command line: JSON shapes, files written, one-line errors with exit 2."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from cli_inprocess import run_cli

from comparisons import paper

LAB = (Path(__file__).parents[1] / "ujoint" / "data" / "lab.toml").read_text()


def ujoint(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "ujoint", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def test_cases_lists_builtins():
    r = ujoint("cases")
    assert r.returncode == 0
    assert r.stdout.splitlines()[0].startswith("automotive") and "lab" in r.stdout


def test_frequencies_json():
    r = ujoint("frequencies", "--case", "lab", "--model", "flexible", "--terms", "4", "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert {"case", "model", "nu", "nu_n"} <= set(doc)
    assert doc["nu_n"] == sorted(doc["nu_n"]) and len(doc["nu_n"]) == 8
    assert doc["nu_n"][2] == pytest.approx(paper.NATURAL_FREQUENCIES["laboratory"][2], rel=0.01)


def test_flutter_json():
    r = ujoint("flutter", "--case", "lab", "--model", "rigid", "--nu", "0.1:2:3", "--json")
    doc = json.loads(r.stdout)
    assert doc["nu"] == [0.1, 1.05, 2.0] and doc["outside_practical_box"] is True
    assert all(g > 0.0021 for g in doc["gamma_f"])


def test_simulate_writes_npz_and_png(tmp_path):
    r = ujoint("simulate", "--model", "flexible", "--terms", "2", "--nu", "0.0605", "--gamma", "0.0002",
               "--revolutions", "5", "--out", str(tmp_path), "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    for name in doc["files"]:
        assert (tmp_path / name).stat().st_size > 0


@pytest.mark.parametrize("args,needle", [
    (["frequencies", "--case", "nosuch"], "not a built-in case"),
    (["frequencies", "--model", "wobbly"], "--model"),
    (["frequencies", "--terms", "0"], "terms"),
    (["flutter", "--nu", "2:1:5"], "--nu"),
    (["flutter", "--nu", "0:1:5"], "--nu"),
    (["flutter", "--nu", "0.1:1:x"], "--nu"),
    (["simulate", "--nu", "0.1", "--gamma", "-1", "--revolutions", "1"], "gamma"),
    (["simulate", "--nu", "0.1", "--gamma", "0"], "--revolutions"),
])
def test_bad_arguments_give_one_line_and_exit_2(args, needle):
    r = ujoint(*args)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in r.stderr


def test_bad_case_file_names_file_and_field(tmp_path):
    bad = tmp_path / "typo.toml"
    bad.write_text(LAB.replace("ky = 7.74", "kyy = 7.74"))
    r = ujoint("frequencies", "--case", str(bad))
    assert r.returncode == 2
    assert str(bad) in r.stderr and "bearing.kyy" in r.stderr and len(r.stderr.splitlines()) == 1


def test_solver_failure_exits_2():
    r = ujoint("simulate", "--model", "rigid-nonlinear", "--nu", "0.067", "--gamma", "0.05",
               "--revolutions", "50", "--initial-deg", "5,5")
    assert r.returncode == 2 and "left the model's domain" in r.stderr


def test_zones_json_shape():
    r = ujoint("zones", "--case", "lab", "--model", "rigid", "--gamma", "0.0008", "--nu", "0.06:0.075",
               "--scan", "151", "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert {"case", "model", "gamma", "intervals"} <= set(doc)
    (iv,) = doc["intervals"]
    assert {"label", "kind", "modes", "nu_lo", "nu_hi", "width_rpm"} <= set(iv)
    assert iv["kind"] == "principal" and iv["modes"] == [1] and iv["label"].startswith("I:")


def test_chart_writes_files(tmp_path):
    r = ujoint("chart", "--model", "rigid", "--nu", "0.06:0.075:12", "--gamma", "0:0.001:4",
               "--damping-ratio", "0.01", "--out", str(tmp_path), "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    for name in doc["files"]:
        assert (tmp_path / name).stat().st_size > 0
    assert doc["liouville_max"] < 1e-8


@pytest.mark.parametrize("args,needle", [
    (["zones", "--gamma", "0.001", "--nu", "0.1:0.05"], "--nu"),
    (["zones", "--gamma", "0.001", "--nu", "abc"], "--nu"),
    (["chart", "--nu", "0.05:0.08:100000", "--gamma", "0:0.001:100000", "--out", "x"], "memory"),
])
def test_stability_bad_input(args, needle):
    r = ujoint(*args)
    assert r.returncode == 2 and needle in r.stderr and len(r.stderr.strip().splitlines()) == 1


# ---- the Exudyn models through the same verbs -----------------------------------------------
def test_frequencies_json_same_shape_for_exudyn_models():
    for twin, extra in (("rigid", ["--model", "exudyn-rigid"]),
                        ("flexible", ["--model", "exudyn-beam", "--elements", "8"])):
        reduced = json.loads(ujoint("frequencies", "--model", twin, "--json").stdout)
        r = ujoint("frequencies", *extra, "--json")
        assert r.returncode == 0, r.stderr
        doc = json.loads(r.stdout)
        assert set(reduced) - {"terms"} <= set(doc)
        assert doc["nu_n"][:2] == pytest.approx(reduced["nu_n"][:2], rel=2e-4)
        assert len(doc["nu_n"]) == len(doc["damping_ratio"]) == len(doc["whirl"])


def test_simulate_exudyn_writes_npz_and_png(tmp_path):
    r = ujoint("simulate", "--model", "exudyn-beam", "--elements", "8", "--nu", "0.0605",
               "--load-law", "nominal-power",
               "--gamma", "0.0002", "--revolutions", "2", "--initial-deg", "0.5,0.5",
               "--out", str(tmp_path), "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["model"] == "exudyn-beam" and doc["elements"] == 8
    assert {"spin_final_mean_ratio", "torque_final_mean_Nm", "U@0.5_peak_mm"} <= set(doc)
    for f in doc["files"]:
        assert (tmp_path / f).stat().st_size > 0


@pytest.mark.parametrize("args, words", [
    (["simulate", "--model", "exudyn-beam", "--elements", "7", "--nu", "0.06", "--gamma", "0",
      "--revolutions", "1"], "--elements"),
    (["simulate", "--model", "exudyn-rigid", "--nu", "0.06", "--gamma", "0", "--revolutions",
      "1", "--rtol", "1e-6"], "--rtol"),
    (["simulate", "--model", "rigid-linear", "--nu", "0.06", "--gamma", "0", "--revolutions",
      "1", "--elements", "8"], "--elements"),
    (["frequencies", "--model", "exudyn-rigid", "--nu", "0.1"], "nu must be 0"),
    (["simulate", "--model", "exudyn-rigid", "--nu", "0.067", "--gamma", "1.0",
      "--revolutions", "2"], "outside the kinematically possible band"),
])
def test_exudyn_errors_are_one_line_exit_2(args, words):
    r = ujoint(*args)
    assert r.returncode == 2
    assert words in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert "Traceback" not in r.stderr


def test_floquet_json_every_multiplier_with_its_mode():
    """Issue: one pair's growth readable from the CLI; the paper form reproduces the old
    model, the consistent form the FE model (both numbers from other models/tests)."""
    base = ["floquet", "--case", "lab", "--nu", "0.02", "--gamma", "0.0008", "--joint-deg", "0,0",
            "--json"]
    docs = {}
    for extra in ([], ["--torque-form", "paper"], ["--model", "fe", "--modes", "8"]):
        code, out, err = run_cli(*base, *extra)  # in this process: the JSON is the point here
        assert code == 0, err
        docs[" ".join(extra)] = json.loads(out)
    cons = docs[""]
    assert cons["torque_form"] == "consistent" and cons["load_type"] == "follower"
    rows = cons["multipliers"]
    assert len(rows) == 12 and {"growth_per_second", "growth_per_revolution", "mode_nu_n",
                                "modulus"} <= set(rows[0])

    def pair(doc, lo, hi):
        return max(m["growth_per_second"] for m in doc["multipliers"] if lo < m["mode_nu_n"] < hi)

    fe = pair(docs["--model fe --modes 8"], 1.5, 1.6)
    assert pair(cons, 1.5, 1.6) == pytest.approx(fe, rel=0.01)
    assert pair(docs["--torque-form paper"], 1.5, 1.6) < 0.0  # damped out as printed


@pytest.mark.parametrize("args,needle", [
    (["floquet", "--nu", "0.02", "--gamma", "0.0008", "--torque-form", "sideways"], "--torque-form"),
    (["floquet", "--nu", "0.02", "--gamma", "0.0008", "--load-type", "twisted"], "--load-type"),
    (["floquet", "--nu", "0.02", "--gamma", "0.0008", "--torque-form", "paper", "--load-type",
      "axial"], "consistent"),
    (["floquet", "--nu", "0.02", "--gamma", "0.0008", "--model", "flexible", "--modes", "4"],
     "--modes"),
    (["floquet", "--nu", "0", "--gamma", "0.0008"], "nu"),
])
def test_torque_flags_errors_are_one_line(args, needle):
    r = ujoint(*args)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and needle in r.stderr


def test_case_name_as_printed_and_exudyn_mode_planes():
    """Outputs call the case 'laboratory', so --case laboratory is accepted; the Exudyn
    frequencies name each mode's plane in text as in JSON (lowest: the soft y spring)."""
    r = ujoint("frequencies", "--case", "laboratory", "--model", "exudyn-rigid")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()[1:]
    assert "y-plane" in lines[0] and "x-plane" in lines[1] and "planar" not in r.stdout


@pytest.mark.slow  # the engines' agreement is tests/test_engines.py's; this is its CLI path
def test_methods_agree_from_the_cli():
    """--method on zones and floquet: Hill's method and the monodromy engines give the same
    zone I edges (1e-5 in nu) and the same spectral radius (1e-8)."""
    edges = {}
    for method in ("monodromy", "hill", "dop853"):
        r = ujoint("zones", "--case", "lab", "--model", "rigid", "--gamma", "0.0008",
                   "--nu", "0.06:0.075", "--scan", "61", "--method", method, "--no-cache",
                   "--json")
        assert r.returncode == 0, r.stderr
        iv = [i for i in json.loads(r.stdout)["intervals"] if i["paper_name"] == "I"][0]
        edges[method] = (iv["nu_lo"], iv["nu_hi"])
    for method in ("hill", "dop853"):
        assert edges[method] == pytest.approx(edges["monodromy"], abs=1e-5)
    rho = {}
    for method in ("monodromy", "hill"):
        r = ujoint("floquet", "--nu", "0.02", "--gamma", "0.0008", "--joint-deg", "0,0",
                   "--method", method, "--json")
        assert r.returncode == 0, r.stderr
        rho[method] = json.loads(r.stdout)["spectral_radius"]
    assert rho["hill"] == pytest.approx(rho["monodromy"], rel=1e-8)


def test_cli_choices_are_the_registry_and_packages_own():
    """The CLI's engine names are the engine package's constants, its checks the suite's, and
    every command's --model choices the registry's models with that analysis."""
    from reduced_models.stability import METHODS as ENGINE_METHODS
    from ujoint import models
    from ujoint.cli import args
    from ujoint.cli.parser import build_parser

    assert args.METHODS == ENGINE_METHODS
    from comparisons.validate import CHECKS

    assert args.CHECK_NAMES == tuple(CHECKS)
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    seen = set()
    for command, sp in sub.choices.items():
        action = next((a for a in sp._actions if a.dest == "model"), None)
        if action is None:
            continue
        seen.add(command)
        # design runs the models of the Floquet chart; every other command is its analysis
        analysis = {"design": "chart"}.get(command, command)
        assert action.help == " | ".join(models.names(analysis, aliases=True, machine=None)), command
    assert seen == {"frequencies", "flutter", "simulate", "floquet", "zones", "chart", "continue",
                    "campbell", "design"}
    from comparisons.design import CHANGES
    from ujoint.cli.parser import DESIGN_CHANGES

    assert DESIGN_CHANGES == tuple(CHANGES)


def test_a_diverging_solve_is_one_line_without_warnings():
    """simulate at a torque of 1e9: numpy's and the models' RuntimeWarnings (overflow,
    invalid value) are not printed before the one-line error."""
    r = ujoint("simulate", "--model", "rigid-linear", "--nu", "0.06", "--gamma", "1e9",
               "--revolutions", "1")
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "RuntimeWarning" not in r.stderr


def test_a_range_starting_below_zero_is_a_value_not_a_flag(tmp_path):
    r = ujoint("chart", "--model", "rigid", "--nu", "0.05:0.08:3", "--gamma", "-1:0.002:5",
               "--out", str(tmp_path))
    assert r.returncode == 2 and "--gamma values >= 0" in r.stderr
    assert "expected one argument" not in r.stderr


def test_messages_carry_no_numpy_reprs():
    r = ujoint("zones", "--model", "rigid", "--gamma", "0.0008", "--nu", "0.05:1e9")
    assert r.returncode == 2 and "1e+09" in r.stderr and "np." not in r.stderr
    assert r.stderr.count("\n") == 1
