"""One task runner for parameter sweeps: stability maps, the optimisation's evaluations, Monte-Carlo
time-domain runs.

`run_tasks(fn, tasks)` returns `[fn(t) for t in tasks]`, in task order, computed

- in this process if `workers == 1` (no pool, no pickling);
- on a local process pool (concurrent.futures.ProcessPoolExecutor) of `workers` processes
  (default: all cores) otherwise;
- on a Dask distributed cluster if `scheduler="tcp://HOST:PORT"` (dask.distributed.Client). The
  scheduler reschedules the tasks of a worker that is lost (up to its `allowed-failures`, 3 by
  default), so a worker killed mid-sweep loses no result (tests/integration/test_sweep.py).

`TaskRunner.as_completed(fn, tasks)` yields each result as its task ends (one task per unit of
work), for long tasks whose results are saved as they come (the acceptance sweep); on a local pool
a dead worker breaks the pool, which is restarted with the unfinished tasks (LOCAL_RETRIES each).

Pool workers never outlive their parent: each one asks the kernel for SIGKILL when its parent dies
(Linux prctl PR_SET_PDEATHSIG; elsewhere a thread watches the parent pid), ignores Ctrl-C (the
parent handles it) and is killed when the runner closes on an exception (Ctrl-C, SIGTERM), so a
parent killed by SIGTERM or SIGKILL leaves no worker behind (tests/integration/test_faults.py).
This module starts no Dask cluster: with `scheduler` the cluster is the user's.

Tasks are sent in chunks (a few per worker), each chunk one unit of work (and of retry). `fn` and
the tasks must be picklable: a module-level function whose module the workers can import (Dask
workers need `vehicle_mbs` installed in their environment). An exception in a task is raised
here. `TaskRunner` keeps the pool or the client open over several calls (e.g. one per generation
of an optimisation).
"""

from __future__ import annotations

import math
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor

from .errors import ScenarioError

#: Chunks per worker: small enough to balance the load, large enough to amortise the transfers.
CHUNKS_PER_WORKER = 4


#: Times a task may lose its local pool worker before `TaskRunner.as_completed` gives up.
LOCAL_RETRIES = 3
#: Seconds between two looks at the parent pid where prctl is not available.
PARENT_POLL = 1.0


def _die_with_parent(parent: int) -> None:
    """Pool worker initialiser: exit when the parent process `parent` dies; leave Ctrl-C and
    SIGTERM to the parent (default SIGTERM: the worker simply ends)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        import ctypes

        PR_SET_PDEATHSIG = 1
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        if os.getppid() != parent:  # the parent died before the request
            os._exit(1)
        return

    def watch():
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _new_pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=workers, initializer=_die_with_parent, initargs=(os.getpid(),))


def _run_chunk(fn, chunk):
    return [fn(task) for task in chunk]


def _chunks(tasks: list, n_chunks: int) -> list[list]:
    size = max(1, math.ceil(len(tasks) / max(1, n_chunks)))
    return [tasks[i : i + size] for i in range(0, len(tasks), size)]


class TaskRunner:
    """Local pool (`workers` processes, default all cores; 1 = in this process) or Dask cluster
    (`scheduler`, an address 'tcp://HOST:PORT'); use as a context manager."""

    def __init__(self, scheduler: str | None = None, workers: int | None = None):
        if workers is not None and workers < 1:
            raise ScenarioError(f"{workers} is not allowed; allowed: >= 1", key="--workers")
        self.scheduler = scheduler
        self._pool = None
        self._client = None
        if scheduler is not None:
            if not scheduler.startswith("tcp://"):
                raise ScenarioError(f"{scheduler!r} is not allowed; allowed: tcp://HOST:PORT", key="--scheduler")
            from dask.distributed import Client

            try:
                self._client = Client(scheduler, timeout="10s", set_as_default=False)
            except OSError as exc:
                raise ScenarioError(f"cannot connect to the Dask scheduler {scheduler}: {exc}", key="--scheduler") from None
            self.workers = max(1, len(self._client.scheduler_info()["workers"]))
        else:
            self.workers = workers or os.cpu_count() or 1
            if self.workers > 1:
                self._pool = _new_pool(self.workers)

    def map(self, fn, tasks, progress: bool = True, desc: str = "tasks", chunks: int | None = None) -> list:
        """[fn(t) for t in tasks] in task order; `chunks` units of work (default CHUNKS_PER_WORKER
        per worker); a tqdm bar over tasks if `progress`."""
        tasks = list(tasks)
        parts = _chunks(tasks, chunks or CHUNKS_PER_WORKER * self.workers)
        bar = _bar(len(tasks), desc) if progress else None
        try:
            if self._client is not None:
                results = self._map_dask(fn, parts, bar)
            elif self._pool is not None:
                results = []
                for part in self._pool.map(_run_chunk, [fn] * len(parts), parts):
                    results.append(part)
                    if bar is not None:
                        bar.update(len(part))
            else:
                results = []
                for part in parts:
                    results.append(_run_chunk(fn, part))
                    if bar is not None:
                        bar.update(len(part))
        finally:
            if bar is not None:
                bar.close()
        return [r for part in results for r in part]

    def _map_dask(self, fn, parts, bar) -> list:
        futures = [self._client.submit(_run_chunk, fn, part, pure=False) for part in parts]
        results = []
        for future in futures:  # in task order; the scheduler retries lost workers' chunks
            results.append(future.result())
            if bar is not None:
                bar.update(len(results[-1]))
        return results

    def as_completed(self, fn, tasks, retries: int = LOCAL_RETRIES):
        """Yield (i, fn(tasks[i])) as each task finishes, in any order, one task per unit of work
        (for long tasks whose results are kept as they come). A local pool whose worker dies
        (BrokenProcessPool) is restarted and the unfinished tasks resubmitted, each at most
        `retries` times; on Dask the scheduler reschedules a lost worker's task."""
        tasks = list(tasks)
        if self._client is not None:
            from dask.distributed import as_completed

            futures = {self._client.submit(fn, t, pure=False): i for i, t in enumerate(tasks)}
            for future in as_completed(futures, loop=self._client.loop):  # this client (not a default one)
                yield futures[future], future.result()
            return
        if self._pool is None:
            for i, t in enumerate(tasks):
                yield i, fn(t)
            return
        from concurrent.futures import as_completed as completed
        from concurrent.futures.process import BrokenProcessPool

        todo, attempts = set(range(len(tasks))), [0] * len(tasks)
        while todo:
            futures = {self._pool.submit(fn, tasks[i]): i for i in sorted(todo)}
            try:
                for future in completed(futures):
                    i = futures[future]
                    result = future.result()
                    todo.discard(i)
                    yield i, result
            except BrokenProcessPool:
                for future, i in futures.items():  # results that came in with the break are kept
                    if i in todo and future.done() and not future.cancelled() and future.exception() is None:
                        todo.discard(i)
                        yield i, future.result()
                for i in todo:
                    attempts[i] += 1
                    if attempts[i] > retries:
                        raise RuntimeError(f"task {i} lost its worker {attempts[i]} times; giving up") from None
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = _new_pool(self.workers)

    def close(self, kill: bool = False) -> None:
        """Shut the pool down (waiting for running tasks) or, with `kill`, stop its workers now."""
        if self._pool is not None:
            if kill:
                # ProcessPoolExecutor has no public way to stop running tasks; its _processes map is
                # stable from Python 3.8 to 3.13
                for proc in list(getattr(self._pool, "_processes", {}).values()):
                    proc.kill()
            self._pool.shutdown(wait=not kill, cancel_futures=True)
            self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None

    def __enter__(self) -> "TaskRunner":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close(kill=exc_type is not None and issubclass(exc_type, KeyboardInterrupt))


def _bar(total: int, desc: str):
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="task", leave=False, delay=1.0)


def simulate_task(task) -> dict:
    """Monte-Carlo task: one time-domain run of the 3-D vehicle (run.physics) for `task` = (scenario
    file or preset, list of 'section.key=value' overrides, duration [s][, irregularity components or
    None: all]) over the scenario's track (its seed); the car body floor accelerations [m/s^2] at
    run.sample_rate and the run status. (Scenario objects do not pickle: the worker loads the scenario.)"""
    from .multibody import signals
    from .multibody.simulate import simulate_scenario
    from .scenario import load_scenario

    source, overrides, duration, *components = task
    scenario = load_scenario(source, list(overrides))
    model, rec = simulate_scenario(scenario, duration, components=components[0] if components else None)
    a = signals.compute(model, rec, slice(None), scenario.vehicle.params.h_floor)
    return {"time": rec.time, "carbody_acc_front": a["carbody_acc_front"], "carbody_acc_rear": a["carbody_acc_rear"],
            "status": rec.status, "wall_time": rec.wall_time}


def run_tasks(fn, tasks, scheduler: str | None = None, workers: int | None = None, progress: bool = True) -> list:
    """[fn(t) for t in tasks], in task order, on a local process pool (default), in this process
    (workers=1) or on a Dask cluster (scheduler='tcp://HOST:PORT'); see the module docstring."""
    with TaskRunner(scheduler, workers) as runner:
        return runner.map(fn, tasks, progress=progress)
