"""The sweep interface: backends give identical results, the cache is sound, a killed sweep
resumes, bad settings are one-line errors."""

import json
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from comparisons.runs import Run, simulate_all
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.stability import chart, chunk_points, floquet
from ujoint import config, sweep
from ujoint.cache import Cache, fingerprint, task_key
from ujoint.errors import InputError, SolverError

# A chart of 9 chunks (flexible N = 3): long enough to kill midway, a few seconds in all.
NUS, GAMMAS = np.linspace(0.70, 0.86, 100), np.linspace(0.0, 0.0021, 120)
CHART_ARGS = ["chart", "--model", "flexible", "--nu", "0.70:0.86:100", "--gamma",
              "0:0.0021:120", "--json"]


def _square(k, xs):
    return [k * x * x for x in xs]


def _die(xs):
    os._exit(1)


def _boom(xs):
    if 3 in xs:
        raise InputError("chunk with 3 refused")
    return list(xs)


def test_map_keeps_order_and_chunks(tmp_path):
    with config.settings(workers=2), sweep.recorded() as stats:
        out = sweep.map(_square, range(10), common=(2,), chunk=3)
    assert out == [2 * x * x for x in range(10)]
    assert len(stats) == 1 and stats[0].chunks == 4 and stats[0].backend == "local"


def test_recorded_blocks_nest():
    """Each open block sees the sweeps run inside it and none from before or after."""
    with config.settings(workers=1):
        sweep.map(_square, range(3), common=(1,))
        with sweep.recorded() as outer:
            sweep.map(_square, range(3), common=(1,), label="a")
            with sweep.recorded() as inner:
                sweep.map(_square, range(3), common=(1,), label="b")
        sweep.map(_square, range(3), common=(1,))
    assert [s.label for s in outer] == ["a", "b"] and [s.label for s in inner] == ["b"]
    assert sweep.summarize(outer)["sweeps"] == 2


def test_error_in_a_worker_reaches_the_caller_unchanged():
    with config.settings(workers=2), pytest.raises(InputError, match="chunk with 3 refused"):
        sweep.map(_boom, range(8), chunk=2)


def test_chunked_floquet_equals_one_batch(lab):
    """The chart through the sweep (several chunks, two workers) gives the spectral radii of
    a single in-process batch, bit for bit."""
    m = FlexibleLinear(lab, 3)
    G, N = np.meshgrid(GAMMAS[::4], NUS[::2], indexing="ij")
    assert N.size > chunk_points(m.n_dof)
    one = floquet(m, N.ravel(), G.ravel())
    with config.settings(workers=2):
        ch = chart(m, NUS[::2], GAMMAS[::4])
    assert np.array_equal(ch.spectral_radius.ravel(), one.spectral_radius)


def test_dask_local_cluster_matches_local_pool(lab):
    distributed = pytest.importorskip("distributed")
    m = FlexibleLinear(lab, 3)
    with config.settings(workers=2):
        local = chart(m, NUS, GAMMAS)
        runs = [Run(RigidLinear(lab), nu, 0.0002, 20) for nu in (0.058, 0.0605, 0.063)]
        local_runs = simulate_all(runs)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        try:
            with config.settings(scheduler=cluster.scheduler_address), \
                    sweep.recorded() as stats:
                remote = chart(m, NUS, GAMMAS)
                assert stats[-1].backend == "dask"
                remote_runs = simulate_all(runs)
        finally:
            sweep.close_clients()
    assert np.array_equal(remote.spectral_radius, local.spectral_radius)
    assert remote.error_estimate == local.error_estimate
    for a, b in zip(local_runs, remote_runs):
        assert np.array_equal(a.x, b.x)


def test_cache_reuses_and_detects_corrupt_entries(lab, tmp_path):
    m = RigidLinear(lab)
    nus, gammas = np.linspace(0.02, 0.15, 300), np.linspace(0, 0.0012, 30)
    with config.settings(workers=1, cache=True, cache_dir=str(tmp_path)), \
            sweep.recorded() as history:
        first = chart(m, nus, gammas)
        assert history[-1].cached == 0
        entries = sorted(tmp_path.glob("??/*.pkl"))
        assert len(entries) == history[-1].chunks == 3
        again = chart(m, nus, gammas)
        assert history[-1].cached == 3
        assert np.array_equal(first.spectral_radius, again.spectral_radius)
        # damage one entry in each way a killed or faulty disk could
        blob = entries[0].read_bytes()
        entries[0].write_bytes(blob[: len(blob) // 2])             # truncated
        entries[1].write_bytes(blob[:40] + b"x" + blob[41:])        # one byte flipped
        entries[2].write_bytes(b"")                                 # empty
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            third = chart(m, nus, gammas)
        assert history[-1].cached == 0
        assert sum("corrupt" in str(w.message) for w in caught) == 3
        assert np.array_equal(first.spectral_radius, third.spectral_radius)
        assert all(Cache(tmp_path).get(p.stem)[0] for p in entries)  # rewritten whole


def test_entry_under_the_wrong_key_is_not_trusted(tmp_path):
    c = Cache(tmp_path)
    c.put("a" * 64, 1.0)
    os.replace(c.path("a" * 64), c.path("a" * 63 + "b"))  # same directory (prefix "aa")
    with pytest.warns(RuntimeWarning, match="corrupt"):
        assert c.get("a" * 63 + "b") == (False, None)


def test_key_follows_contents_not_file(lab, tmp_path):
    from ujoint.cases import load_case

    p = tmp_path / "copy.toml"
    p.write_text((Path(__file__).parents[1] / "ujoint" / "data" / "lab.toml").read_text())
    same = load_case(str(p))
    assert same.source != lab.source
    assert task_key(_square, RigidLinear(same)) == task_key(_square, RigidLinear(lab))
    assert task_key(_square, RigidLinear(lab.replace(kx=25.0))) != task_key(_square, RigidLinear(lab))
    assert task_key(_square, FlexibleLinear(lab, 3)) != task_key(_square, FlexibleLinear(lab, 4))
    assert fingerprint(0.1) != fingerprint(np.nextafter(0.1, 1.0))  # exact, not rounded
    with pytest.raises(TypeError):
        fingerprint(lambda x: x)


def _default_sigint():
    # a child inherits an ignored SIGINT (nohup, a background CI step) and would then not
    # see the Ctrl-C this test sends; a terminal user's ujoint has the default handler
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _ujoint(*args, env=None, **kw):
    return subprocess.Popen([sys.executable, "-m", "ujoint", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env,
                            preexec_fn=_default_sigint, **kw)


def _wait_for_entries(cache_dir, n, proc, timeout=120):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if Cache(cache_dir).count() >= n:
            return
        if proc.poll() is not None:
            pytest.fail(f"sweep ended before it could be killed: {proc.stderr.read()}")
        time.sleep(0.05)
    pytest.fail("no chunk finished in time")


@pytest.fixture(scope="module")
def reference_chart(tmp_path_factory):
    out = tmp_path_factory.mktemp("reference")
    p = _ujoint(*CHART_ARGS, "--out", str(out), "--no-cache", "--workers", "1")
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 0, stderr
    return np.load(out / "chart_laboratory_flexible.npz"), json.loads(stdout)


# the serial kill is the pool's without workers: the slow tier runs it
@pytest.mark.parametrize("how", [pytest.param("SIGKILL serial", marks=pytest.mark.slow),
                                 "SIGKILL pool", "SIGINT pool"])
@pytest.mark.xdist_group("reference-chart")  # one worker builds the reference chart
def test_killed_chart_resumes_to_identical_result(how, tmp_path, reference_chart):
    ref, ref_doc = reference_chart
    cache = tmp_path / "cache"
    workers = "1" if "serial" in how else "2"
    args = [*CHART_ARGS, "--out", str(tmp_path / "a"), "--cache-dir", str(cache),
            "--workers", workers]
    p = _ujoint(*args, start_new_session=True)
    _wait_for_entries(cache, 2, p)
    if how.startswith("SIGKILL"):
        os.killpg(p.pid, signal.SIGKILL)  # the command and its workers, no chance to clean up
        p.wait(timeout=30)
        assert p.returncode == -signal.SIGKILL
    else:
        os.killpg(p.pid, signal.SIGINT)  # as Ctrl-C at a terminal: the whole group
        _, stderr = p.communicate(timeout=60)
        assert p.returncode == 130
        assert stderr.strip().splitlines()[-1].startswith("ujoint: interrupted")
        assert "Traceback" not in stderr
    done = Cache(cache).count()
    assert 2 <= done < ref_doc["sweep"]["chunks"]
    assert not list(cache.glob("??/.tmp-*")) or how.startswith("SIGKILL")
    q = _ujoint(*args)
    stdout, stderr = q.communicate(timeout=300)
    assert q.returncode == 0, stderr
    doc = json.loads(stdout)
    assert doc["sweep"]["cached"] >= done
    res = np.load(tmp_path / "a" / "chart_laboratory_flexible.npz")
    assert np.array_equal(res["spectral_radius"], ref["spectral_radius"])
    assert float(res["error_estimate"]) == float(ref["error_estimate"])


def test_worker_that_dies_is_reported(lab):
    with config.settings(workers=2), pytest.raises(SolverError, match="worker process died"):
        sweep.map(_die, [3, 4], chunk=1)


def _squares_in_a_lane(k, n):
    """A task as validate's checks are: a sweep of its own inside, and what it saw."""
    c = config.current()
    return sweep.map(_square, range(n), common=(k,)), (c.workers, c.cache, c.cache_dir,
                                                       c.progress)


def _lane_boom(k):
    if k == 1:
        raise InputError(f"task {k} refused")
    return k


def _lane_dies(k):
    os._exit(1)


def test_tasks_side_by_side_give_what_they_give_one_after_the_other(tmp_path):
    """Two lanes: each task's values those of the serial run, the tasks started in the
    order given and never more than two at once, each lane with the parent's cache and
    its share of the workers (one of two), progress off."""
    tasks = [(k, 3 + k) for k in range(5)]
    with config.settings(workers=2, cache=True, cache_dir=str(tmp_path)):
        events = list(sweep.side_by_side(_squares_in_a_lane, tasks, lanes=2))
    starts = [e[1] for e in events if e[0] == "start"]
    assert starts == list(range(5))
    running, most = set(), 0
    for e in events:
        (running.add if e[0] == "start" else running.remove)(e[1])
        most = max(most, len(running))
    assert most == 2 and not running
    done = {e[1]: e[2] for e in events if e[0] == "done"}
    for k, n in tasks:
        assert done[k][0] == [k * x * x for x in range(n)]
        assert done[k][1] == (1, True, str(tmp_path), False)
    with config.settings(workers=1):
        serial = list(sweep.side_by_side(_squares_in_a_lane, tasks, lanes=1))
    assert [e for e in serial if e[0] == "done"][2][2][0] == done[2][0]


def _blas_in_lane(k):
    return sweep._blas_threads()


def test_a_lane_runs_with_the_parents_blas_threads():
    """The BLAS thread count changes low digits of some results (exudyn-beam's at-rest
    frequencies by 6e-5), so a lane takes the parent's, whatever a new process starts
    with: here one, set in the parent."""
    from threadpoolctl import threadpool_limits

    with config.settings(workers=2), threadpool_limits(1, user_api="blas"):
        parent = sweep._blas_threads()
        seen = [e[2] for e in sweep.side_by_side(_blas_in_lane, [(0,), (1,)], lanes=2)
                if e[0] == "done"]
    assert parent and set(parent.values()) == {1}
    assert seen == [parent, parent]


def test_lanes_follow_the_backend_and_the_tasks():
    with config.settings(workers=2):
        assert (sweep.lanes(1), sweep.lanes(2), sweep.lanes(8)) == (1, 2, 2)
    with config.settings(workers=1):
        assert sweep.lanes(8) == 1
    with config.settings(workers=3, scheduler="tcp://127.0.0.1:1"):
        assert sweep.lanes(8) == 1  # the cluster takes the sweeps inside each task


def test_a_lane_error_reaches_the_caller_and_a_dead_lane_is_reported():
    with config.settings(workers=2), pytest.raises(InputError, match="task 1 refused"):
        list(sweep.side_by_side(_lane_boom, [(0,), (1,)], lanes=2))
    with config.settings(workers=2), pytest.raises(SolverError, match="checks: the process of "
                                                                     r"task \d of 2 died"):
        list(sweep.side_by_side(_lane_dies, [(0,), (1,)], lanes=2, label="checks"))


LANE_SCRIPT = """
import sys
sys.path.insert(0, {here!r})
from lanetask import task
from ujoint import config, sweep

if __name__ == "__main__":
    with config.settings(workers=2):
        list(sweep.side_by_side(task, [(0,), (1,)], lanes=2))
"""


def test_lanes_of_a_killed_parent_exit(tmp_path):
    """SIGKILL of the process that runs the lanes: each lane (a task that would sleep two
    minutes) is gone within a few seconds, not left running its check."""
    (tmp_path / "lanetask.py").write_text(
        "import os, time\n"
        "def task(k):\n"
        f"    open(os.path.join({str(tmp_path)!r}, f'lane{{k}}.pid'), 'w').write(str(os.getpid()))\n"
        "    time.sleep(120)\n")
    (tmp_path / "run.py").write_text(LANE_SCRIPT.format(here=str(tmp_path)))
    proc = subprocess.Popen([sys.executable, str(tmp_path / "run.py")], cwd=tmp_path,
                            env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])})
    pids = [tmp_path / f"lane{k}.pid" for k in (0, 1)]
    t0 = time.time()
    while not all(p.exists() and p.read_text() for p in pids):
        assert proc.poll() is None and time.time() - t0 < 60, "the lanes did not start"
        time.sleep(0.1)
    lanes = [int(p.read_text()) for p in pids]
    proc.kill()
    proc.wait()
    t0 = time.time()
    def running(pid):
        try:
            return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
        except OSError:
            return False

    alive = lanes
    while alive and time.time() - t0 < 10:
        time.sleep(0.2)
        alive = [q for q in lanes if running(q)]
    assert not alive, f"lanes {alive} still running after their parent was killed"


def test_progress_bar_only_when_asked(capsys):
    with config.settings(workers=1, progress=False):
        sweep.map(_square, range(4), common=(1,))
    assert capsys.readouterr().err == ""
    with config.settings(workers=1, progress=True):
        sweep.map(_square, range(4), common=(1,), label="squares")
    assert "squares" in capsys.readouterr().err


# ---- settings and their errors ----------------------------------------------------------------
def _run(*args, env_extra=None):
    env = {**os.environ, **(env_extra or {})}
    return subprocess.run([sys.executable, "-m", "ujoint", *args], capture_output=True,
                          text=True, env=env, timeout=120)


def _one_line(r):
    lines = r.stderr.strip().splitlines()
    return r.returncode == 2 and len(lines) == 1 and lines[0].startswith("ujoint: error:")


def test_scheduler_that_does_not_answer(tmp_path):
    import socket

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cfg = tmp_path / "config.toml"
    cfg.write_text("connect_timeout = 1\n")
    r = _run("chart", "--nu", "0.05:0.08:4", "--gamma", "0:0.001:2", "--out", str(tmp_path),
             "--scheduler", f"tcp://127.0.0.1:{port}", env_extra={"UJOINT_CONFIG": str(cfg)})
    assert _one_line(r) and f"127.0.0.1:{port}" in r.stderr and "answers" in r.stderr


@pytest.mark.parametrize("text, needle", [
    ("workers = [1\n", "malformed TOML"),
    ("worker = 2\n", "unknown key 'worker'"),
    ("workers = 0\n", "workers"),
    ("scheduler = 'localhost'\n", "scheduler"),
    ("cache = 'yes'\n", "cache"),
])
def test_bad_config_file(tmp_path, text, needle):
    cfg = tmp_path / "config.toml"
    cfg.write_text(text)
    r = _run("zones", "--gamma", "0.0008", "--nu", "0.06:0.07", "--scan", "11",
             env_extra={"UJOINT_CONFIG": str(cfg)})
    assert _one_line(r) and needle in r.stderr and str(cfg) in r.stderr


@pytest.mark.parametrize("args, needle", [
    (["--workers", "0"], "workers"),
    (["--scheduler", "8786"], "scheduler"),
])
def test_bad_sweep_flags(args, needle, tmp_path):
    r = _run("chart", "--nu", "0.05:0.08:4", "--gamma", "0:0.001:2", "--out", str(tmp_path), *args)
    assert _one_line(r) and needle in r.stderr


def test_settings_are_checked():
    before = config.current()
    with pytest.raises(InputError, match="workers"):
        config.configure(workers=-1)
    assert config.current() == before  # a refused change changes nothing


def test_long_simulation_shows_revolutions(lab, capsys):
    from multibody import make_model
    from multibody.simulate import simulate as simulate_multibody
    from reduced_models import RigidNonlinear
    from reduced_models.response import simulate

    with config.settings(progress=True):
        simulate(RigidNonlinear(lab), 0.0605, 0.0002, 3)
        assert "rigid-nonlinear nu=0.0605" in capsys.readouterr().err
        simulate_multibody(make_model("exudyn-rigid", lab), 0.0605, 0.0002, 2)
        assert "exudyn-rigid nu=0.0605" in capsys.readouterr().err
    simulate(RigidNonlinear(lab), 0.0605, 0.0002, 3)  # not a terminal: no bar
    assert capsys.readouterr().err == ""


def test_progress_lines_in_a_log():
    """Without a terminal (a log, CI) a long command still reports: a plain line with the
    fraction done and an estimate of the time left, at most every LINE_EVERY seconds."""
    import time

    from ujoint import progress

    assert progress.LINE_EVERY <= 30.0
    with config.settings(progress=None):  # stdout is captured here: not a terminal
        assert isinstance(progress.bar(10, "chart", "chunk"), progress.Lines)
    with config.settings(progress=False):
        assert not isinstance(progress.bar(10, "chart", "chunk"), progress.Lines)
    got = []
    lines = progress.Lines(40, "zones lab", "chunk", every=0.05, write=got.append)
    lines.update(4)
    assert got == []  # not before the first period
    time.sleep(0.06)
    lines.update(6)
    assert len(got) == 1 and got[0].startswith("zones lab: 10/40 chunk (25 %)") and "left" in got[0]
    lines.update(1)
    assert len(got) == 1  # at most one line per period


def test_the_cache_key_follows_every_module_of_the_packages(tmp_path):
    """An edit in a subpackage (comparisons/checks, ujoint/cli) or a built-in case file
    changes the code version, as an edit at the top does; a file outside the packages not."""
    from ujoint.cache import PACKAGES, source_hash

    for pkg in PACKAGES:
        (tmp_path / pkg / "sub").mkdir(parents=True)
        (tmp_path / pkg / "top.py").write_text("x = 1\n")
        (tmp_path / pkg / "sub" / "deep.py").write_text("y = 1\n")
    (tmp_path / "ujoint" / "data.toml").write_text("a = 1\n")
    before = source_hash(tmp_path)
    seen = {before}
    for path, text in (("comparisons/sub/deep.py", "y = 2\n"), ("ujoint/data.toml", "a = 2\n"),
                       ("multibody/top.py", "x = 2\n")):
        (tmp_path / path).write_text(text)
        seen.add(source_hash(tmp_path))
    assert len(seen) == 4
    (tmp_path / "notes.py").write_text("z = 1\n")
    assert source_hash(tmp_path) in seen
