"""Command-line details: a closed pipe ends quietly, flags that do not apply to
the chosen model are refused in one line, and the Exudyn modes name their plane in text."""

import json
import os
import subprocess
import sys

import pytest
from cli_inprocess import run_cli


# ---- 1. a reader that stops early (`ujoint ... | head -1`) -------------------------------
@pytest.mark.parametrize("buffered", [True, False])
@pytest.mark.parametrize("args", [["cases", "--json"], ["cases"],
                                  ["frequencies", "--model", "rigid", "--json"], ["--help"]])
def test_closed_pipe_ends_quietly(args, buffered):
    """The reading end is closed before the command writes (it needs 0.5 s to import), so
    the output meets a broken pipe: at print when stdout is unbuffered (PYTHONUNBUFFERED),
    at the final flush when it is buffered. Either way: no traceback, no "Exception ignored"
    at exit, status 1 (Python's documented handling). Unbuffered --help exits 0: argparse
    drops a failed write of the help itself."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    if not buffered:
        env["PYTHONUNBUFFERED"] = "1"
    p = subprocess.Popen([sys.executable, "-m", "ujoint", *args], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=env)
    p.stdout.close()
    err = p.stderr.read().decode()
    p.stderr.close()
    code = p.wait(timeout=120)
    assert err == ""
    assert code == (0 if args == ["--help"] and not buffered else 1)


def test_head_reads_the_first_line():
    """Through a real pipe: ``ujoint cases | head -1`` prints the first line, stderr empty."""
    r = subprocess.run(f"{sys.executable} -m ujoint cases | head -1", shell=True,
                       capture_output=True, text=True, timeout=120)
    assert r.stdout.startswith("automotive") and len(r.stdout.splitlines()) == 1
    assert r.stderr == ""


# ---- 2. flags that do not apply to the model ------------------------------------------------
SIM = ["--nu", "0.06", "--gamma", "0", "--revolutions", "1"]
PT = ["--nu", "0.06", "--gamma", "0.0008"]


@pytest.mark.parametrize("args, flag, model", [
    # --end: the ends that pin the shaft exist for the FE shaft and the beam only
    (["simulate", "--model", "rigid-linear", "--end", "pinned", *SIM], "--end", "rigid-linear"),
    (["simulate", "--model", "exudyn-rigid", "--end", "pinned", *SIM], "--end", "exudyn-rigid"),
    # --terms: Galerkin terms of the flexible model only
    (["frequencies", "--model", "exudyn-rigid", "--terms", "4"], "--terms", "exudyn-rigid"),
    (["frequencies", "--model", "exudyn-beam", "--terms", "4"], "--terms", "exudyn-beam"),
    (["simulate", "--model", "exudyn-rigid", "--terms", "4", *SIM], "--terms", "exudyn-rigid"),
    (["simulate", "--model", "exudyn-beam", "--terms", "4", *SIM], "--terms", "exudyn-beam"),
    (["frequencies", "--model", "rigid", "--terms", "4"], "--terms", "rigid"),
    (["frequencies", "--model", "fe", "--terms", "4"], "--terms", "fe"),
    (["simulate", "--model", "rigid-nonlinear", "--terms", "4", *SIM], "--terms", "rigid-nonlinear"),
    (["floquet", "--model", "rigid", "--terms", "4", *PT], "--terms", "rigid"),
    (["floquet", "--model", "fe", "--terms", "4", *PT], "--terms", "fe"),
    (["flutter", "--model", "rigid", "--terms", "4"], "--terms", "rigid"),
    (["zones", "--model", "fe", "--terms", "4", "--gamma", "0.0008", "--nu", "0.06:0.07"],
     "--terms", "fe"),
    (["chart", "--model", "rigid", "--terms", "4", "--nu", "0.06:0.07:3", "--gamma", "0:0.001:2",
      "--out", "OUT"], "--terms", "rigid"),
    # the existing ones, on the commands that have them
    (["frequencies", "--model", "flexible", "--elements", "8"], "--elements", "flexible"),
    (["frequencies", "--model", "exudyn-rigid", "--modes", "4"], "--modes", "exudyn-rigid"),
    (["frequencies", "--model", "fe", "--beam-theory", "rayleigh"], "--beam-theory", "fe"),
    # case overrides that the chosen model does not read
    (["floquet", "--model", "rigid", "--torque-form", "paper", *PT], "--torque-form", "rigid"),
    (["floquet", "--model", "exudyn-beam", "--torque-form", "paper", *PT], "--torque-form",
     "exudyn-beam"),
    (["frequencies", "--model", "rigid", "--material-damping", "0.01"], "--material-damping",
     "rigid"),
    (["simulate", "--model", "exudyn-rigid", "--material-damping", "0.01", *SIM],
     "--material-damping", "exudyn-rigid"),
    # the Exudyn models' multipliers: --modes is the beam's, --method hill the reduced ones'
    (["floquet", "--model", "exudyn-rigid", "--modes", "3", *PT], "--modes", "exudyn-rigid"),
])
def test_flags_that_do_not_apply_are_refused(tmp_path, args, flag, model):
    args = [str(tmp_path) if a == "OUT" else a for a in args]
    code, out, err = run_cli(*args)
    lines = err.strip().splitlines()
    assert code == 2 and out == "" and len(lines) == 1, err
    assert lines[0].startswith(f"ujoint: error: {flag} applies to ") and \
        lines[0].endswith(f"only, not --model {model}"), lines[0]


@pytest.mark.parametrize("args", [
    ["frequencies", "--model", "flexible", "--terms", "2", "--json"],
    ["simulate", "--model", "rigid-nonlinear", "--bearing-law", "fixed-axes", "--nu", "0.06",
     "--gamma", "0", "--revolutions", "0.5", "--json"],
    ["simulate", "--model", "rigid-exact", "--load-law", "constant", "--nu", "0.06",
     "--gamma", "0.0002", "--revolutions", "0.5", "--json"],
])
def test_flags_that_apply_are_taken(args):
    code, out, err = run_cli(*args)
    assert code == 0, err
    doc = json.loads(out)
    if "--terms" in args:
        assert len(doc["nu_n"]) == 4  # 2 terms per plane


def test_renamed_flags_are_not_taken_for_abbreviations():
    """--bearing and --load (the Exudyn options before the idealization was declared in the
    case) are unknown now; argparse's abbreviations are off, so neither is read as a prefix
    of --bearing-law or --load-law."""
    for flag in ("--bearing", "--load"):
        code, out, err = run_cli("simulate", "--model", "exudyn-rigid", flag, "fixed", *SIM)
        assert code == 2 and len(err.strip().splitlines()) == 1 and "unrecognized" in err, err


def test_exudyn_floquet_refuses_hill_and_beam_modes_outside_floquet():
    code, _, err = run_cli("floquet", "--model", "exudyn-rigid", "--method", "hill", *PT)
    assert code == 2 and "--method hill applies to rigid-linear, flexible, fe;" in err \
        and "exudyn-rigid's multipliers come from perturbed runs" in err
    code, _, err = run_cli("frequencies", "--model", "exudyn-beam", "--modes", "3")
    assert code == 2 and "--modes applies to exudyn-beam in floquet and zones only" in err


def test_exudyn_rigid_floquet_json(lab):
    """The multibody multipliers through the CLI, in the reduced models' JSON shape."""
    code, out, err = run_cli("floquet", "--model", "exudyn-rigid", "--joint-deg", "0,0",
                             "--nu", "0.066938", "--gamma", "0.0008", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["model"] == "exudyn-rigid" and len(doc["multipliers"]) == 4
    assert {"modulus", "growth_per_revolution", "mode_nu_n", "mode_index"} <= set(
        doc["multipliers"][0])
    from comparisons.points import straight
    from reduced_models import RigidLinear
    from reduced_models.stability import floquet

    eq21 = float(floquet(RigidLinear(straight(lab)), 0.066938, 0.0008).growth_per_revolution()[0])
    assert abs(doc["multipliers"][0]["growth_per_revolution"] - eq21) < 1e-3


# ---- 3. the Exudyn modes name their plane in text as in JSON -------------------------------
def test_exudyn_beam_text_names_each_modes_plane():
    base = ["frequencies", "--case", "automotive", "--model", "exudyn-beam", "--elements", "8",
            "--torsion", "elastic"]
    code, out, err = run_cli(*base)
    assert code == 0, err
    code, js, err = run_cli(*base, "--json")
    assert code == 0, err
    kinds = json.loads(js)["kind"]
    rows = [row for row in out.splitlines() if row.lstrip().startswith("nu_n")]
    assert len(rows) == len(kinds) >= 4
    for row, kind in zip(rows, kinds):
        assert kind in ("x-plane", "y-plane") and f"  {kind}  " in row, (row, kind)
    assert "planar" not in out
