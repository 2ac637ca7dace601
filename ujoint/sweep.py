"""The one interface every parameter sweep goes through.

A sweep is a list of chunks and a function: ``fn(*common, chunk)`` is computed for every
chunk (``common`` is what all chunks share: the model, the settings). :func:`run` returns
the results in chunk order, whatever ran them:

* in this process, when there is one chunk left to compute or one worker;
* a local pool of worker processes (``spawn``), by default one per core; each worker's
  compiled kernels get ``cores // workers`` threads so the machine is not oversubscribed;
* a Dask distributed cluster when the settings name a scheduler (``--scheduler``, or
  ``scheduler`` in the config file, :mod:`ujoint.config`).

The chunking is fixed by the caller, never by the backend or the number of workers, and a
chunk's arithmetic does not depend on where it runs, so every backend gives bit-identical
results.

With the cache on (:mod:`ujoint.cache`), each finished chunk is stored under its key as
soon as it is done (by the worker that computed it, for local workers), and a chunk found
in the cache is not computed again. That is also how a sweep resumes: kill it at any
moment (SIGINT, SIGKILL), start it again, and it computes only the chunks that were not
finished.

A chunk that raises stops the sweep with that error (already finished chunks stay
cached); a worker that dies is reported as a :class:`~ujoint.errors.SolverError`.
"""

from __future__ import annotations

import atexit
import concurrent.futures as cf
import contextlib
import dataclasses
import multiprocessing
import os
import time
from dataclasses import dataclass

from . import config, progress
from .cache import Cache, resolve_dir, task_key
from .errors import InputError, SolverError


@dataclass
class SweepStats:
    label: str
    chunks: int
    cached: int
    backend: str
    workers: int
    wall: float

    def to_dict(self):
        return {"label": self.label, "chunks": self.chunks, "cached": self.cached,
                "backend": self.backend, "workers": self.workers, "wall_s": round(self.wall, 3)}


_RECORDERS: list[list[SweepStats]] = []  # the open recorded() blocks, innermost last


@contextlib.contextmanager
def recorded():
    """``with recorded() as stats:`` collects the :class:`SweepStats` of every sweep run
    inside the block (nested blocks each collect theirs), for reports and the CLI."""
    stats: list[SweepStats] = []
    _RECORDERS.append(stats)
    try:
        yield stats
    finally:
        for i in range(len(_RECORDERS) - 1, -1, -1):  # by identity: empty lists are equal
            if _RECORDERS[i] is stats:
                del _RECORDERS[i]
                break


def _limit_threads(threads: int):
    try:
        import numba
    except ImportError:
        return
    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))


def _single_threaded_blas():
    """BLAS limited to one thread while chunks run. Their BLAS calls are on tiny matrices,
    and OpenBLAS's idle threads spin, taking the cores from the compiled kernel's threads
    and from other workers (measured: 1.37x -> 1.78x for two kernel threads in-process)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def _execute(fn, common, chunk, key, cache_dir, threads):
    """What a worker runs: one chunk, no nested pools, no bars; stored before returning."""
    if threads:
        _limit_threads(threads)
    with _single_threaded_blas(), config.settings(workers=1, scheduler=None, cache=False,
                                                  progress=False):
        value = fn(*common, chunk)
    if cache_dir is not None:
        Cache(cache_dir).put(key, value)
    return value


def summarize(stats) -> dict:
    """Totals over several sweeps (e.g. everything one command ran)."""
    stats = list(stats)
    return {"sweeps": len(stats), "chunks": sum(s.chunks for s in stats),
            "cached": sum(s.cached for s in stats),
            "backend": sorted({s.backend for s in stats}), "wall_s":
                round(sum(s.wall for s in stats), 3)}


# ---- backends --------------------------------------------------------------------------------
_POOL: dict = {}
_CLIENTS: dict = {}


def _local_pool(workers: int) -> cf.ProcessPoolExecutor:
    pool = _POOL.get(workers)
    if pool is None:
        _shutdown_pools()
        pool = cf.ProcessPoolExecutor(max_workers=workers, initializer=_worker_init,
                                      mp_context=multiprocessing.get_context("spawn"))
        _POOL[workers] = pool
    return pool


def _worker_init():
    # Ctrl-C reaches the whole process group; the parent handles it and stops the workers,
    # which would otherwise each print a traceback.
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _kill_pool(pool):
    procs = getattr(pool, "_processes", None) or {}
    for p in list(procs.values()):
        if p.is_alive():
            p.terminate()
    pool.shutdown(wait=False, cancel_futures=True)


def _shutdown_pools():
    for w, pool in list(_POOL.items()):
        pool.shutdown(wait=True, cancel_futures=True)
        del _POOL[w]


atexit.register(_shutdown_pools)


def dask_client(address: str, timeout: float):
    """A connected ``distributed.Client`` for ``address`` (reused), or an InputError that
    says the scheduler does not answer."""
    client = _CLIENTS.get(address)
    if client is not None:
        return client
    try:
        from distributed import Client
    except ImportError:
        raise InputError(f"scheduler {address}: Dask is not installed "
                         "(pip install 'dask[distributed]')") from None
    import logging

    logging.getLogger("distributed").setLevel(logging.CRITICAL)
    try:
        client = Client(address, timeout=f"{timeout}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"scheduler {address}: no Dask scheduler answers within "
                         f"{timeout:g} s ({detail[:120]})") from None
    _CLIENTS[address] = client
    return client


def close_clients():
    for a, c in list(_CLIENTS.items()):
        c.close()
        del _CLIENTS[a]


atexit.register(close_clients)


# ---- the sweep -----------------------------------------------------------------------------
def run(fn, chunks, *, common=(), label="sweep") -> list:
    """``[fn(*common, c) for c in chunks]``, cached, in parallel, with a progress bar; its
    :class:`SweepStats` go to every open :func:`recorded` block.

    ``fn`` must be a module-level function and ``common`` and the chunks picklable (they
    travel to worker processes) and describable by :func:`ujoint.cache.fingerprint`
    (they make the cache key).
    """
    t0 = time.perf_counter()
    cfg = config.current()
    chunks = list(chunks)
    # checked here too (the CLI checks first, naming its flag): a library call with a bad
    # $UJOINT_CACHE_DIR fails in one line before the first chunk
    cache = Cache(resolve_dir(cfg.cache_dir, "cache_dir setting")) if cfg.cache else None
    keys = [task_key(fn, list(common), c) for c in chunks] if cache is not None else [None] * len(chunks)
    out: list = [None] * len(chunks)
    todo = []
    for i, k in enumerate(keys):
        hit, value = cache.get(k) if cache is not None else (False, None)
        if hit:
            out[i] = value
        else:
            todo.append(i)
    cached = len(chunks) - len(todo)
    if cfg.scheduler:
        backend, workers = "dask", None
    elif cfg.n_workers > 1 and len(todo) > 1:
        backend, workers = "local", min(cfg.n_workers, len(todo))
    else:
        backend, workers = "serial", 1
    with progress.bar(len(chunks), label, "chunk") as bar:
        bar.update(cached)
        if backend == "serial" or not todo:
            with _single_threaded_blas():
                for i in todo:
                    out[i] = fn(*common, chunks[i])
                    if cache is not None:
                        cache.put(keys[i], out[i])
                    bar.update()
        elif backend == "local":
            _run_local(fn, common, chunks, keys, todo, out, cache, cfg, bar, label)
        else:
            workers = _run_dask(fn, common, chunks, keys, todo, out, cache, cfg, bar)
    stats = SweepStats(label, len(chunks), cached, backend, workers or 1,
                       time.perf_counter() - t0)
    for rec in _RECORDERS:
        rec.append(stats)
    return out


def map(fn, items, *, common=(), chunk: int = 1, label="sweep") -> list:
    """Flat form of :func:`run`: ``fn(*common, items[a:b])`` returns one result per item;
    the items are cut into chunks of ``chunk``."""
    items = list(items)
    if chunk < 1:
        raise InputError(f"chunk must be >= 1, got {chunk!r}")
    parts = [items[a:a + chunk] for a in range(0, len(items), chunk)]
    flat = []
    for part, res in zip(parts, run(fn, parts, common=common, label=label)):
        if len(res) != len(part):
            raise SolverError(f"sweep {label!r}: a chunk of {len(part)} items returned "
                              f"{len(res)} results")
        flat.extend(res)
    return flat


def _run_local(fn, common, chunks, keys, todo, out, cache, cfg, bar, label):
    workers = min(cfg.n_workers, len(todo))
    threads = max(1, config.available_cores() // workers)
    pool = _local_pool(cfg.n_workers)
    cache_dir = cache.dir if cache is not None else None
    futures = {}
    try:
        for i in todo:
            futures[pool.submit(_execute, fn, common, chunks[i], keys[i], cache_dir, threads)] = i
        for f in cf.as_completed(futures):
            out[futures[f]] = f.result()
            bar.update()
    except cf.process.BrokenProcessPool:
        _POOL.pop(cfg.n_workers, None)
        raise SolverError(f"sweep {label!r}: a worker process died (killed, or out of "
                          "memory); finished chunks are cached, run again to resume") from None
    except Exception:
        for f in futures:
            f.cancel()
        raise
    except BaseException:  # interrupted: do not wait for the running chunks
        _POOL.pop(cfg.n_workers, None)
        _kill_pool(pool)
        raise


# ---- tasks side by side ------------------------------------------------------------------------
def lanes(tasks: int) -> int:
    """How many of ``tasks`` independent long tasks (e.g. validate's checks) run side by
    side: one per local worker process, at most one per task; 1 under a Dask scheduler (its
    cluster takes the sweeps inside each task) or for a single task."""
    cfg = config.current()
    if cfg.scheduler or tasks < 2:
        return 1
    return min(cfg.n_workers, tasks)


def _lane_init(parent: int):
    """A lane ignores Ctrl-C (the parent stops it) and exits when its parent is gone: a
    killed ``validate`` (SIGKILL, SIGTERM) must not leave checks running for minutes."""
    import threading

    _worker_init()

    def watch():
        while True:
            time.sleep(1.0)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _blas_threads() -> dict | None:
    """Each BLAS library's threads in this process now, by its file prefix (numpy's and
    scipy's OpenBLAS are two libraries; both loaded first); None without threadpoolctl."""
    try:
        import scipy.linalg  # noqa: F401  (loads scipy's own BLAS)
        from threadpoolctl import threadpool_info
    except ImportError:
        return None
    return {i["prefix"]: i["num_threads"] for i in threadpool_info() if i.get("user_api") == "blas"}


def _lane(settings: dict, threads: int, blas: dict | None, fn, args):
    """What a lane process runs: one task under ``settings`` (the parent's, with the lane's
    share of the workers for the task's own sweeps and progress off: the parent reports),
    ``threads`` for its compiled kernels, and the parent's BLAS threads, set explicitly (a
    spawned process may start with another count: one in a CI run): the code outside the
    chunks must give the numbers it gives there (exudyn-beam's at-rest eigenproblem moves
    by 6e-5 from two BLAS threads to one)."""
    _limit_threads(threads)
    limits = contextlib.nullcontext()
    if blas:
        import scipy.linalg  # noqa: F401  (both BLAS libraries loaded before they are set)
        from threadpoolctl import threadpool_limits

        limits = threadpool_limits(limits=blas)
    with limits, config.settings(**settings):
        return fn(*args)


def side_by_side(fn, tasks, lanes: int, label: str = "tasks"):
    """``fn(*task)`` for every task, at most ``lanes`` at a time, each in a lane process of
    its own (spawn; see :func:`_lane`): a generator of ``("start", i)`` when task ``i``
    starts (in the order given) and ``("done", i, value)`` when it finishes (in the order
    they finish). The tasks must be independent: each computes as it would alone, so the
    values are those of ``[fn(*t) for t in tasks]`` (the sweeps inside give the same numbers
    on any backend), only the wall time changes.

    A task that raises stops the rest with its error; a lane process that dies is a
    :class:`~ujoint.errors.SolverError`; an interrupt kills the lanes at once, and a lane
    whose parent was killed exits within a second (:func:`_lane_init`). With ``lanes`` 1
    the tasks run here, one after the other."""
    tasks = list(tasks)
    if lanes <= 1 or len(tasks) < 2:
        for i, t in enumerate(tasks):
            yield ("start", i)
            yield ("done", i, fn(*t))
        return
    _shutdown_pools()  # the lanes take the cores; idle sweep workers would only hold memory
    cfg = config.current()
    # each lane's share: of the workers for its sweeps (one of two on two cores: its chunks
    # run in the lane), of the cores for its kernels
    settings = {**dataclasses.asdict(cfg), "workers": max(1, cfg.n_workers // lanes),
                "progress": False}
    threads, blas = max(1, config.available_cores() // lanes), _blas_threads()
    pool = cf.ProcessPoolExecutor(max_workers=lanes, initializer=_lane_init,
                                  initargs=(os.getpid(),),
                                  mp_context=multiprocessing.get_context("spawn"))
    running, nxt = {}, 0
    try:
        while nxt < len(tasks) or running:
            while nxt < len(tasks) and len(running) < lanes:
                running[pool.submit(_lane, settings, threads, blas, fn, tasks[nxt])] = nxt
                yield ("start", nxt)
                nxt += 1
            finished, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for f in sorted(finished, key=running.get):
                i = running.pop(f)
                try:
                    value = f.result()
                except cf.process.BrokenProcessPool:
                    raise SolverError(f"{label}: the process of task {i + 1} of {len(tasks)} "
                                      "died (killed, or out of memory)") from None
                yield ("done", i, value)
        pool.shutdown(wait=True)
    except BaseException:  # an error, an interrupt or a consumer that stopped: no waiting
        _kill_pool(pool)
        raise


def _run_dask(fn, common, chunks, keys, todo, out, cache, cfg, bar):
    from distributed import as_completed

    client = dask_client(cfg.scheduler, cfg.connect_timeout)
    futures = {}
    try:
        for i in todo:
            f = client.submit(_execute, fn, common, chunks[i], keys[i], None, 1, pure=False)
            futures[f] = i
        for f in as_completed(list(futures), loop=client.loop):
            i = futures[f]
            out[i] = f.result()
            if cache is not None:
                cache.put(keys[i], out[i])
            bar.update()
    except BaseException:
        client.cancel(list(futures))
        raise
    return len(client.scheduler_info().get("workers", {})) or 1
