"""The sweep engine (vehicle_mbs.sweep) on a local process pool and on a real Dask cluster: a
LocalCluster with a scheduler and two worker processes on loopback. Results must equal the local
ones, in task order, and a worker killed mid-sweep must lose no result."""

import os
import sys
import threading
import time
from pathlib import Path

import cloudpickle
import numpy as np
import pytest

from vehicle_mbs.errors import ScenarioError
from vehicle_mbs.linear.assembly import LinearModel
from vehicle_mbs.linear.stability import hunting_index
from vehicle_mbs.scenario import load_scenario
from vehicle_mbs.sweep import TaskRunner, run_tasks

pytestmark = pytest.mark.integration

# The Dask workers cannot import this test module by name: send its functions by value.
cloudpickle.register_pickle_by_value(sys.modules[__name__])

SCENARIO = str(Path(__file__).resolve().parents[2] / "scenarios" / "paper_350kmh.toml")


def map_block(task):
    """One block of a stability map: zeta of the hunting mode over k values [N/m] at one c [N*s/m]."""
    k, c = task
    lm = LinearModel.from_scenario(load_scenario(SCENARIO))
    return hunting_index(lm, 350 / 3.6, k=np.asarray(k), c=c)[0]


def slow_square(x):
    time.sleep(0.25)
    return x * x, os.getpid()


def fails(x):
    raise ValueError(f"task {x} failed")


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=":0") as c:
        yield c


def stability_tasks():
    return [(np.linspace(5e6, 2e7, 6), c) for c in np.linspace(1e5, 4e6, 5)]


def test_local_pool_equals_in_process():
    tasks = stability_tasks()
    inline = run_tasks(map_block, tasks, workers=1, progress=False)
    pool = run_tasks(map_block, tasks, workers=2, progress=False)
    for a, b in zip(inline, pool):
        np.testing.assert_array_equal(a, b)
    assert run_tasks(slow_square, [], workers=2, progress=False) == []


def test_dask_results_equal_local_in_order(cluster):
    tasks = stability_tasks()
    local = run_tasks(map_block, tasks, workers=1, progress=False)
    remote = run_tasks(map_block, tasks, scheduler=cluster.scheduler_address, progress=False)
    assert len(remote) == len(local)
    for a, b in zip(local, remote):
        np.testing.assert_array_equal(a, b)


def test_worker_killed_mid_sweep_loses_no_result(cluster):
    from dask.distributed import Client

    tasks = list(range(24))
    out = {}

    def sweep():
        with TaskRunner(cluster.scheduler_address) as runner:
            out["results"] = runner.map(slow_square, tasks, progress=False, chunks=len(tasks))

    thread = threading.Thread(target=sweep)
    with Client(cluster.scheduler_address, set_as_default=False) as client:
        before = set(client.scheduler_info()["workers"])
        thread.start()
        deadline = time.monotonic() + 20
        victim = None
        while victim is None and time.monotonic() < deadline:  # a worker busy after its first results
            time.sleep(0.05)
            busy = [w for w, keys in client.processing().items() if keys]
            done = client.run(lambda dask_worker: len(dask_worker.data))
            victim = next((w for w in busy if done.get(w)), None)
        assert victim is not None, "no worker computed a result"
        with pytest.raises(Exception):  # the worker exits while answering
            client.run(os._exit, 1, workers=[victim])
        thread.join(60)
        assert not thread.is_alive()
        after = set(client.scheduler_info()["workers"])
    assert out["results"] is not None and [r[0] for r in out["results"]] == [x * x for x in tasks]
    assert victim in before and victim not in after  # the worker did die (its nanny starts another)
    assert len({r[1] for r in out["results"]}) >= 2


def test_errors_are_raised_and_bad_addresses_rejected():
    with pytest.raises(ValueError, match="task 3 failed"):
        run_tasks(fails, [3], workers=1, progress=False)
    with pytest.raises(ValueError, match="failed"):
        run_tasks(fails, [1, 2], workers=2, progress=False)
    with pytest.raises(ScenarioError, match="tcp://HOST:PORT"):
        run_tasks(slow_square, [1], scheduler="localhost:8786")
    with pytest.raises(ScenarioError, match="workers"):
        run_tasks(slow_square, [1], workers=0)


def test_optimisation_on_dask_equals_local(cluster, tmp_path):
    # The optimiser's evaluations through the same runner: a Dask run equals the in-process one.
    from vehicle_mbs.optimise import optimise

    sc = load_scenario(SCENARIO)
    local = optimise(sc, ["no-inerter"], 6, 2, seed=3, output=tmp_path / "l.h5", workers=1, progress=False)["no-inerter"]
    remote = optimise(sc, ["no-inerter"], 6, 2, seed=3, output=tmp_path / "r.h5", scheduler=cluster.scheduler_address,
                      progress=False)["no-inerter"]
    for a, b in zip(local.F + local.X, remote.F + remote.X):
        np.testing.assert_allclose(a, b, rtol=1e-12)
