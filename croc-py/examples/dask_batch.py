"""A batch of transitions on a Dask cluster (here a local one).

A planner that tests more transitions than one machine answers in time
sends them to a cluster: `croc.Scenario` and `croc.Solution` pickle (as
their JSON), so they travel to the workers and back as they are. Each
task solves a chunk with `croc.solve_all`, which uses every core of its
worker; chunks, not single scenarios, keep the scheduler's overhead (about
a millisecond per task) small against the solves (tens of microseconds).

    python croc-py/examples/dask_batch.py [SCHEDULER_ADDRESS]

Without an address it starts a local cluster of two worker processes,
and checks the answers against solving the same batch here.
"""

import pathlib
import sys

import numpy as np
from dask.distributed import Client, LocalCluster

import croc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def scenarios(count):
    """The walking step with its goal moved along x: a family a planner
    would test, built as variants of one scenario."""
    base = croc.Scenario.load(ROOT / "croc-cli" / "scenarios" / "walking_step.toml")
    return [base.replace(goal={"c": [float(x), 0.0, 0.8]}) for x in np.linspace(0.0, 0.6, count)]


def chunks(items, size):
    return [items[i : i + size] for i in range(0, len(items), size)]


def solve_on(client, batch, chunk=100):
    """The answers to `batch`, in order, solved on the cluster's workers."""
    futures = client.map(croc.solve_all, chunks(batch, chunk))
    return [answer for part in client.gather(futures) for answer in part]


def main():
    batch = scenarios(2000)
    if len(sys.argv) > 1:
        with Client(sys.argv[1]) as client:
            answers = solve_on(client, batch)
    else:
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster:
            with Client(cluster) as client:
                answers = solve_on(client, batch)
        # The cluster's answers are this process's, value for value.
        assert answers == croc.solve_all(batch)
    feasible = sum(a.feasible for a in answers)
    reach = max((float(s.to_dict()["goal"]["c"][0]) for s, a in zip(batch, answers) if a.feasible), default=None)
    print(f"{len(answers)} transitions, {feasible} feasible; the farthest goal reached: {reach} m")


if __name__ == "__main__":
    main()
