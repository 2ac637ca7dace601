"""Output and cache folders are checked before any work; files are written atomically by
one writer; a write that fails after the work says what was computed and where it went."""

import os
import re
import stat
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import pytest
from cli_inprocess import run_cli

from ujoint import paths
from ujoint.cache import Cache
from ujoint.errors import CacheWarning, InputError

ROOT = Path(__file__).parents[1]
CHART = ["chart", "--case", "lab", "--model", "rigid", "--nu", "0.05:0.08:3",
         "--gamma", "0:0.001:2"]
SIMULATE = ["simulate", "--model", "rigid-linear", "--nu", "0.0605", "--gamma", "0.0002",
            "--revolutions", "2"]
IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


_cli = run_cli


@pytest.fixture
def no_work(monkeypatch):
    """Any computation fails the test: the checks must come first."""
    import reduced_models.flutter
    import reduced_models.response
    import reduced_models.stability
    from ujoint import sweep

    def computed(*a, **k):
        raise AssertionError("work started before the folder check")

    for mod, name in ((reduced_models.stability, "chart"), (reduced_models.response, "simulate"),
                      (reduced_models.flutter, "flutter_boundary"), (sweep, "run")):
        monkeypatch.setattr(mod, name, computed)


def _one_line_error(code, err, *needles):
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and lines[0].startswith("ujoint: error:"), err
    for needle in needles:
        assert str(needle) in lines[0], (needle, lines[0])
    return lines[0]


@pytest.fixture
def a_file(tmp_path):
    f = tmp_path / "results.txt"
    f.write_text("not a folder\n")
    return f


# ---- checked before any work ------------------------------------------------------------
def test_out_that_is_a_file(a_file, no_work):
    code, out, err = _cli(*CHART, "--out", str(a_file))
    _one_line_error(code, err, "--out", a_file, "is a file")
    assert out == "" and a_file.read_text() == "not a folder\n"


def test_out_under_a_file(a_file, no_work):
    target = a_file / "sub" / "dir"
    code, _, err = _cli(*CHART, "--out", str(target))
    _one_line_error(code, err, "--out", target, f"under the file {a_file}")


def test_bad_cache_dir_flag(a_file, tmp_path, no_work):
    for bad in (a_file, a_file / "cache"):
        code, _, err = _cli(*CHART, "--out", str(tmp_path / "out"), "--cache-dir", str(bad))
        _one_line_error(code, err, "--cache-dir", bad)
    assert not (tmp_path / "out").exists()  # a refused command leaves no folder behind


def test_bad_cache_env_var(a_file, tmp_path, monkeypatch, no_work):
    monkeypatch.setenv("UJOINT_CACHE_DIR", str(a_file / "cache"))
    code, _, err = _cli(*CHART, "--out", str(tmp_path / "out"))
    _one_line_error(code, err, "UJOINT_CACHE_DIR", a_file / "cache")


def test_bad_cache_dir_in_config_file(a_file, tmp_path, monkeypatch, no_work):
    cfg = tmp_path / "config.toml"
    cfg.write_text(f'cache_dir = "{a_file}"\n')
    monkeypatch.setenv("UJOINT_CONFIG", str(cfg))
    code, _, err = _cli(*CHART, "--out", str(tmp_path / "out"))
    _one_line_error(code, err, f"cache_dir in {cfg}", a_file)


def test_bad_cache_env_var_from_the_command_line(a_file, tmp_path):
    """End to end, as a user runs it: a separate process, exit status 2, fast."""
    env = {**os.environ, "UJOINT_CACHE_DIR": str(a_file), "PYTHONPATH": str(ROOT)}
    r = subprocess.run([sys.executable, "-m", "ujoint", *CHART, "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, env=env, timeout=120)
    _one_line_error(r.returncode, r.stderr, "UJOINT_CACHE_DIR", a_file)
    assert r.stdout == "" and not (tmp_path / "o").exists()


def test_no_cache_ignores_a_bad_cache_folder(a_file, tmp_path, monkeypatch):
    """--no-cache writes no cache, so its folder is not checked (nor is it for commands
    that never sweep)."""
    monkeypatch.setenv("UJOINT_CACHE_DIR", str(a_file))
    code, _, err = _cli(*CHART, "--out", str(tmp_path / "out"), "--no-cache", "--workers", "1")
    assert code == 0, err
    assert _cli("cases")[0] == 0


@pytest.mark.parametrize("command", [
    CHART,
    SIMULATE,
    ["flutter", "--case", "lab", "--model", "rigid", "--nu", "0.1:2:3"],
    ["reproduce", "--case", "lab"],
    ["validate", "--case", "lab", "--quick"],
])
def test_every_command_with_out_checks_it(command, a_file, no_work):
    code, _, err = _cli(*command, "--out", str(a_file))
    _one_line_error(code, err, "--out", a_file)


def test_empty_out_is_refused(no_work):
    _one_line_error(*_cli(*CHART, "--out", "")[::2], "--out")


@pytest.mark.skipif(IS_ROOT, reason="root may write into a 0o500 folder")
def test_unwritable_folder(tmp_path, no_work):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        code, _, err = _cli(*CHART, "--out", str(ro))
        _one_line_error(code, err, "--out", ro, "not writable")
        code, _, err = _cli(*CHART, "--out", str(ro / "new"))
        _one_line_error(code, err, "--out", ro / "new", "cannot be created")
        code, _, err = _cli(*CHART, "--out", str(tmp_path / "o"), "--cache-dir", str(ro / "c"))
        _one_line_error(code, err, "--cache-dir", ro / "c")
    finally:
        ro.chmod(stat.S_IRWXU)


def test_unwritable_folder_as_any_user(tmp_path, monkeypatch, no_work):
    """The same refusals with os.access saying no, so that they are tested under root too."""
    ro = tmp_path / "ro"
    ro.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **k: (
        False if Path(p) == ro and mode & os.W_OK else real(p, mode, **k)))
    code, _, err = _cli(*CHART, "--out", str(ro))
    _one_line_error(code, err, "--out", ro, "not writable")
    code, _, err = _cli(*CHART, "--out", str(ro / "a" / "b"))
    _one_line_error(code, err, "--out", ro / "a" / "b", f"{ro} is not writable")


def test_check_writable_dir_accepts_new_and_existing(tmp_path):
    assert paths.check_writable_dir(tmp_path, "--out") == tmp_path
    new = tmp_path / "a" / "b"
    assert paths.check_writable_dir(new, "--out") == new
    assert not new.exists()  # checked, not created


# ---- one atomic writer ------------------------------------------------------------------
def test_atomic_write_text_bytes_and_mode(tmp_path):
    paths.atomic_write(tmp_path / "a.txt", "héllo\n")
    paths.atomic_write(tmp_path / "b.bin", b"\x00\x01")
    assert (tmp_path / "a.txt").read_text(encoding="utf-8") == "héllo\n"
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o666 & ~umask
    paths.atomic_write(tmp_path / "p", b"x", mode=0o600)
    assert stat.S_IMODE((tmp_path / "p").stat().st_mode) == 0o600 & ~umask
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin", "p"]


def test_atomic_write_failure_is_one_line_and_leaves_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "report.md"
    target.write_text("old")

    def full(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", full)
    with pytest.raises(InputError) as err:
        paths.atomic_write(target, "new")
    assert str(err.value) == f"could not write {target}: No space left on device"
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["report.md"]
    with pytest.raises(InputError, match=re.escape(f"could not write {tmp_path / 'no' / 'x'}")):
        paths.atomic_write(tmp_path / "no" / "x", "y")


def test_atomic_write_interrupted_leaves_no_temp_file(tmp_path, monkeypatch):
    def interrupted(fd):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        paths.atomic_write(tmp_path / "x", "y")
    assert list(tmp_path.iterdir()) == []


def test_one_atomic_writer_for_the_project():
    from comparisons import reproduce

    assert reproduce.atomic_write is paths.atomic_write
    users = [str(f.relative_to(ROOT)) for pkg in ("ujoint", "reduced_models", "multibody",
                                                   "comparisons")
             for f in sorted((ROOT / pkg).glob("*.py")) if "os.replace(" in f.read_text()]
    assert users == ["ujoint/paths.py"]


def test_cache_entries_stay_private_and_a_full_disk_only_warns(tmp_path, a_file):
    c = Cache(tmp_path / "cache")
    assert c.put("a" * 64, 1.0) is True
    assert stat.S_IMODE(c.path("a" * 64).stat().st_mode) & 0o077 == 0
    assert c.get("a" * 64) == (True, 1.0)
    broken = Cache(a_file / "cache")  # under a file: every write fails
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert broken.put("b" * 64, 2.0) is False
        assert broken.put("c" * 64, 3.0) is False
    assert len(caught) == 1 and issubclass(caught[0].category, CacheWarning)
    assert "not being stored" in str(caught[0].message)


def test_cache_warning_is_one_line_on_the_command_line(tmp_path, monkeypatch):
    import ujoint.cache

    def fail(path, data, mode=0o666):
        raise InputError(f"could not write {path}: No space left on device")

    monkeypatch.setattr(ujoint.cache, "atomic_write", fail)
    monkeypatch.setattr(ujoint.cache, "_UNWRITABLE", set())
    code, out, err = _cli(*CHART, "--out", str(tmp_path / "out"), "--cache-dir",
                          str(tmp_path / "cache"), "--workers", "1")
    assert code == 0, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ujoint: warning: cache "), err
    assert "No space left" in lines[0]
    assert (tmp_path / "out" / "chart_laboratory_rigid.npz").exists()


# ---- a write that fails after the work ------------------------------------------------
@pytest.fixture
def out_fails(monkeypatch):
    """``atomic_write`` fails for one folder (the disk filled up during the run)."""
    real = paths.atomic_write
    broken = []

    def write(path, data, mode=0o666):
        if broken and Path(path).parent == broken[0]:
            raise InputError(f"could not write {path}: No space left on device")
        return real(path, data, mode)

    monkeypatch.setattr(paths, "atomic_write", write)
    return broken


@pytest.mark.parametrize("command,what,names", [
    (CHART + ["--no-cache", "--workers", "1"], "3 x 2 chart of laboratory, rigid",
     ["chart_laboratory_rigid.npz", "chart_laboratory_rigid.png"]),
    (SIMULATE, "2-revolution run of laboratory, rigid-linear",
     ["laboratory_rigid-linear_nu0.0605_G0.0002.npz"]),
])
def test_results_are_rescued_when_out_fails_after_the_work(tmp_path, out_fails, command, what,
                                                           names):
    out = tmp_path / "out"
    out_fails.append(out)
    code, stdout, err = _cli(*command, "--out", str(out))
    line = _one_line_error(code, err, what, "was computed", f"could not write {out}",
                           "No space left")
    rescue = Path(re.search(r" in (\S+) instead$", line).group(1))
    try:
        for name in names:
            assert (rescue / name).stat().st_size > 0
        assert rescue.parent == Path(tempfile.gettempdir())
    finally:
        for f in rescue.iterdir():
            f.unlink()
        rescue.rmdir()


def test_nothing_written_is_said_too(tmp_path, monkeypatch):
    def never(path, data, mode=0o666):
        raise InputError(f"could not write {path}: Read-only file system")

    monkeypatch.setattr(paths, "atomic_write", never)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    with pytest.raises(InputError) as err:
        paths.write_outputs(tmp_path / "out", {"a.npz": b"x"}, "the run")
    msg = str(err.value)
    assert msg.startswith("the run was computed but not written: could not write ")
    assert "temp folder failed too" in msg and "\n" not in msg
    assert list((tmp_path / "tmp").iterdir()) == []  # no empty rescue folder left


def test_reproduce_part_that_cannot_be_saved_says_so(tmp_path, monkeypatch):
    from comparisons import reproduce

    monkeypatch.setattr(reproduce, "frequency_table", lambda case: {"paper": [], "models": {}})

    def fail(path, text, mode=0o666):
        raise InputError(f"could not write {path}: No space left on device")

    monkeypatch.setattr(reproduce, "atomic_write", fail)
    from ujoint.cases import load_case

    with pytest.raises(InputError, match=r"part 'frequencies' was computed but not saved .*"
                                         r"No space left.*nothing was saved"):
        reproduce.run(load_case("lab"), tmp_path / "out", progress=lambda s: None)


def test_plotting_leaves_the_users_backend_alone():
    """A notebook's inline backend survives a plot: the library never calls
    ``matplotlib.use`` (a fresh interpreter on the pdf backend, a chart and a response
    plotted, the backend still pdf)."""
    code = ("import matplotlib; matplotlib.use('pdf'); import numpy as np\n"
            "from ujoint.cases import load_case\n"
            "from reduced_models import RigidLinear\n"
            "from reduced_models.stability import chart\n"
            "ch = chart(RigidLinear(load_case('lab')), np.linspace(0.05, 0.07, 3), [0, 8e-4])\n"
            "ch.plot()\n"
            "assert matplotlib.get_backend() == 'pdf', matplotlib.get_backend()\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
