"""Folders and files the project writes: checked before the work, written atomically.

Every command that writes (``--out``, ``--cache-dir``, ``$UJOINT_CACHE_DIR``) checks its
folder with :func:`check_writable_dir` before any computation, so a typo or a read-only
disk costs a second, not the hours of a sweep. Every file is written with
:func:`atomic_write` (one implementation for reports, figures, arrays and cache entries),
so a killed run leaves either the whole file or the previous one, and a write that fails
is one line naming the file instead of a traceback. :func:`write_outputs` saves the files
of an expensive result and, when the chosen folder fails after the computation, rescues
them in the system temp folder and says where.
"""

from __future__ import annotations

import io
import os
import secrets
import shutil
import tempfile
from pathlib import Path

from .errors import InputError


def check_writable_dir(path, what: str) -> Path:
    """``Path(path)`` if it is, or can be created as, a folder this process can write in;
    else :class:`InputError` naming ``what`` (the flag or variable) and the path.

    Nothing is created: a refused command leaves no empty folders behind. Creatability
    is judged by the nearest existing ancestor (a folder we can write and enter)."""
    if path is None or str(path).strip() == "":
        raise InputError(f"{what}: the folder must not be empty")
    p = Path(path).expanduser()
    if os.path.lexists(p) and not os.path.exists(p):
        raise InputError(f"{what} {p}: is a broken symbolic link, not a folder")
    if os.path.exists(p):
        if not os.path.isdir(p):
            raise InputError(f"{what} {p}: is a file, not a folder")
        if not os.access(p, os.W_OK | os.X_OK):
            raise InputError(f"{what} {p}: folder is not writable")
        return p
    absolute = p.absolute()
    for ancestor in absolute.parents:
        if os.path.lexists(ancestor) and not os.path.exists(ancestor):
            raise InputError(f"{what} {p}: cannot be created, {ancestor} is a broken "
                             f"symbolic link")
        if os.path.exists(ancestor):
            if not os.path.isdir(ancestor):
                raise InputError(f"{what} {p}: cannot be created, it lies under the file "
                                 f"{ancestor}")
            if not os.access(ancestor, os.W_OK | os.X_OK):
                raise InputError(f"{what} {p}: cannot be created, {ancestor} is not writable")
            return p
    # not reached: the root folder always exists
    raise InputError(f"{what} {p}: cannot be created, no existing parent folder")


def atomic_write(path, data, mode: int = 0o666) -> Path:
    """Write ``data`` (str as UTF-8, or bytes) to ``path`` whole or not at all.

    A temporary file in the same folder (``.tmp-NAME.PID.RANDOM``, so that concurrent
    writers never share one) is written, flushed and fsynced, then renamed over ``path``
    with ``os.replace`` (atomic on POSIX and Windows). ``mode`` is subject to the umask;
    the cache passes 0o600 (its pickles must stay private). A failure (disk full, folder
    gone, permission lost) removes the temporary file and raises a one-line
    :class:`InputError` ``could not write PATH: REASON``; an interrupt removes it too."""
    path = Path(path)
    blob = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    tmp = path.with_name(f".tmp-{path.name}.{os.getpid()}.{secrets.token_hex(4)}")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
        with open(fd, "wb") as fh:
            fh.write(blob)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        _unlink(tmp)
        raise InputError(f"could not write {path}: {exc.strerror or exc}") from None
    except BaseException:
        _unlink(tmp)
        raise
    return path


def _unlink(path: Path):
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass


def npz_bytes(save) -> bytes:
    """The bytes of an ``.npz`` written by ``save(file)`` (a result's ``save`` method,
    which hands the file object to ``np.savez``), so that it can go through
    :func:`atomic_write`."""
    buf = io.BytesIO()
    save(buf)
    return buf.getvalue()


def write_outputs(out, files: dict, what: str) -> Path:
    """Write ``files`` (name -> str or bytes) into folder ``out``; returns the folder.

    For results that took long to compute: if ``out`` fails now (after the work; it was
    checked before), the files are written to a fresh folder in the system temp folder
    and an :class:`InputError` says what was computed (``what``), why ``out`` failed and
    where the files are; if that fails too, it says that nothing was written."""
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        for name, data in files.items():
            atomic_write(out / name, data)
        return out
    except (OSError, InputError) as exc:
        first = _reason(exc, out)
    rescue = None
    try:
        rescue = Path(tempfile.mkdtemp(prefix="ujoint-rescue-"))
        for name, data in files.items():
            atomic_write(rescue / name, data)
    except (OSError, InputError) as exc:
        if rescue is not None:  # leave no half-filled rescue folder behind
            shutil.rmtree(rescue, ignore_errors=True)
        raise InputError(f"{what} was computed but not written: {first}; the temp folder "
                         f"failed too ({_reason(exc, None)})") from None
    raise InputError(f"{what} was computed but {first}; saved {', '.join(files)} in "
                     f"{rescue} instead") from None


def _reason(exc, out) -> str:
    if isinstance(exc, InputError):
        return str(exc)
    return f"could not write {out}: {exc.strerror or exc}" if out else str(exc)
