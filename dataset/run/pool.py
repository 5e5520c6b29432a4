"""Worker pools: spawned processes (``concurrent.futures``), or Ray's drop-in ``Pool``.

Spawned workers start clean (a parent holding an EGL renderer makes forked workers hang) and are
pinned to one BLAS/torch/numba thread each, so ``N`` workers use ``N`` cores and results do not
depend on thread scheduling. ``--backend ray`` runs the same worker functions through
``ray.util.multiprocessing.Pool`` (the optional ``ray`` extra, also in ``dev``; ``RAY_ADDRESS``
selects a cluster, else a small local instance is started for the run and shut down after it).
"""

from __future__ import annotations

import os
import sys
from typing import Any

from dexgrasp_env.errors import InvalidArgumentError, WorkerError

BACKENDS = ("process", "ray")
_THREAD_VARS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


def init_worker() -> None:
    """Pool initializer: one thread per worker for every numeric library.

    BLAS variables only act if set before the library loads (a spawned child may already have
    imported numpy while unpickling its task); torch and numba are limited through their runtime
    APIs (changing ``NUMBA_NUM_THREADS`` after numba started makes its next compile fail).
    Rendering needs nothing here: a worker inherits the parent's ``MUJOCO_GL``, and this module
    imports :mod:`dexgrasp_env` (its platform-aware default) before any mujoco import.
    """
    for var in _THREAD_VARS:
        os.environ[var] = "1"
    import numba
    import torch

    torch.set_num_threads(1)
    numba.set_num_threads(1)


class InProcessPool:
    """One worker, run in the calling process (no spawn: scripts need no ``__main__`` guard).

    Tasks run with one torch and numba thread, like a pool worker, so the records do not depend
    on the worker count; the caller's thread settings are restored by :meth:`close`.
    """

    def __init__(self) -> None:
        import numba
        import torch

        self._threads = (torch.get_num_threads(), numba.get_num_threads())
        torch.set_num_threads(1)
        numba.set_num_threads(1)

    def imap_unordered(self, func: Any, jobs: Any) -> Any:
        """Lazily apply ``func`` to each job, in order."""
        return map(func, jobs)

    def close(self) -> None:
        """Restore the caller's torch and numba thread counts."""
        import numba
        import torch

        torch.set_num_threads(self._threads[0])
        numba.set_num_threads(self._threads[1])

    def join(self) -> None:
        """Nothing to wait for (tasks ran synchronously)."""


class ProcessPool:
    """``workers`` spawned processes (``concurrent.futures``), each started by
    :func:`init_worker`. Unlike ``multiprocessing.Pool``, which replaces a dead worker and waits
    forever for the task it held, a worker that dies (killed, out of memory, a segfault, a script
    whose spawned workers cannot import it) ends the run with a :class:`WorkerError`."""

    def __init__(self, workers: int) -> None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        self._executor = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=init_worker)

    def imap_unordered(self, func: Any, jobs: Any) -> Any:
        """Apply ``func`` to every job on the workers; results as they finish. A task's own
        exception is raised as it is; a dead worker raises :class:`WorkerError`."""
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool

        futures = [self._executor.submit(func, job) for job in jobs]
        try:
            for future in as_completed(futures):
                yield future.result()
        except BrokenProcessPool as err:
            raise WorkerError(f"a worker process died while running {getattr(func, '__name__', func)} "
                              f"(killed, out of memory, a crash in native code, or a script without "
                              f"an 'if __name__ == \"__main__\":' guard); finished tasks are kept, "
                              f"rerun to resume") from err
        finally:
            for future in futures:
                future.cancel()

    def terminate(self) -> None:
        """Cancel the tasks not started and stop waiting for the workers."""
        self._executor.shutdown(wait=False, cancel_futures=True)

    def close(self) -> None:
        """No more tasks (the executor takes none after :meth:`imap_unordered`)."""

    def join(self) -> None:
        """Wait for the workers to exit."""
        self._executor.shutdown(wait=True, cancel_futures=True)


def make_pool(backend: str, workers: int, address: str | None = None) -> Any:
    """A pool with ``imap_unordered`` / ``close`` / ``join`` running :func:`init_worker` first.

    ``backend="process"`` with one worker runs the tasks in this process (:class:`InProcessPool`).

    Args:
        backend: ``"process"`` (multiprocessing, spawn) or ``"ray"``.
        workers: number of worker processes (>= 1).
        address: with ``"ray"``, the cluster to run on (``host:port`` of its head, as
            ``ray start --head`` prints it); None: ``RAY_ADDRESS``, else a local instance.
    """
    if workers < 1:
        raise InvalidArgumentError(f"workers must be >= 1, got {workers}")
    if address is not None and backend != "ray":
        raise InvalidArgumentError(f"address {address!r} names a Ray cluster; it needs backend "
                                   f"'ray', got {backend!r}")
    if backend == "process" and workers == 1:
        return InProcessPool()
    if backend == "process":
        return ProcessPool(workers)
    if backend == "ray":
        return ray_pool(workers, address)
    raise InvalidArgumentError(f"unknown backend {backend!r}; valid choices: {', '.join(BACKENDS)}")


class _RayPool:
    """``ray.util.multiprocessing.Pool`` that shuts down the local Ray instance it started."""

    def __init__(self, pool: Any, started: bool) -> None:
        self._pool, self._started = pool, started

    def imap_unordered(self, func: Any, jobs: Any) -> Any:
        """Apply ``func`` to each job on the Ray workers, results as they finish."""
        return self._pool.imap_unordered(func, jobs)

    def terminate(self) -> None:
        """Stop the workers now."""
        self._pool.terminate()

    def close(self) -> None:
        """No more tasks."""
        self._pool.close()

    def join(self) -> None:
        """Wait for the workers; shut down the local Ray instance if this pool started it."""
        self._pool.join()
        if self._started:
            import ray

            ray.shutdown()


def ray_pool(workers: int, address: str | None = None) -> _RayPool:
    """A Ray pool of ``workers`` processes: on the cluster at ``address`` (else the one
    ``RAY_ADDRESS`` names), on a Ray already initialised by the caller, or else on a small local
    instance started here
    (``workers`` CPUs, no dashboard, the workers' ``PYTHONPATH`` this process's ``sys.path``, as
    a spawned worker's) and shut down by ``join``."""
    try:
        import ray
        from ray.util.multiprocessing import Pool as RayPool
    except ImportError as exc:
        raise InvalidArgumentError(
            "backend 'ray' needs the optional extra: pip install 'dexgrasp[ray]'"
        ) from exc
    started = not ray.is_initialized()
    if started:
        address = address or os.environ.get("RAY_ADDRESS") or None
        path = os.pathsep.join(p for p in sys.path if p)  # workers import what this process can
        local = {} if address else {"num_cpus": workers,
                                    "runtime_env": {"env_vars": {"PYTHONPATH": path}}}
        ray.init(address=address, include_dashboard=False, log_to_driver=False, **local)
    return _RayPool(RayPool(processes=workers, initializer=init_worker), started)


__all__ = ["BACKENDS", "ProcessPool", "init_worker", "make_pool", "ray_pool"]
