"""Ensembles fanned out over a Dask cluster (README, "Distributed runs"):
each task flies a shard of sample ids into its own folder of part files on a
shared file system, and `merge` writes the one result set, byte for byte
the single-process run's.

    from dask.distributed import Client
    import dtraj.distributed
    client = Client("tcp://scheduler:8786")          # or Client(LocalCluster(...))
    report = dtraj.distributed.run_on_dask(client, "case.toml", "out/case", shards=64, samples=10**7)

Tasks name the case by its path (a Case holds loaded fields and meshes and
does not travel); every worker reads it and its inputs, and the shards'
manifests make merge refuse parts flown from other files. A task that fails
or is lost is simply run again: a shard folder keeps its finished parts.
"""

import os

from . import load_case, merge, run_shard, shard_ranges


def _case(case_path, samples=None, seed=None):
    case = load_case(case_path)
    if samples is not None:
        case.samples = samples
    if seed is not None:
        case.seed = seed
    return case


def fly_shard(case_path, begin, end, folder, samples=None, seed=None, threads=1):
    """A Dask task (any picklable-by-reference function works): samples
    [begin, end) of the case at `case_path` (with `samples`, `seed` as
    `dtraj run --samples` would set them) as the shard `folder`. Returns
    run_shard's report; raises if the shard is not complete."""
    report = run_shard(_case(case_path, samples, seed), begin, end, folder, threads=threads)
    if report["missing"]:
        raise RuntimeError(f"shard {folder}: samples {report['missing']} still missing")
    return report


def run_on_dask(client, case_path, out, shards=None, samples=None, seed=None, threads=1, history=True):
    """Flies the case's ensemble as `shards` tasks on the Dask `client`
    (default: 4 per worker thread), their folders under OUT/shards/, then
    merges them into `out`. Returns merge's report."""
    case = _case(case_path, samples, seed)
    if shards is None:
        shards = 4 * max(1, sum(client.nthreads().values()))
    ranges = shard_ranges(case.size, shards)
    folders = [os.path.join(str(out), "shards", f"shard_{a}_{b}") for a, b in ranges]
    futures = client.map(fly_shard, [str(case_path)] * len(ranges), [a for a, _ in ranges], [b for _, b in ranges],
                         folders, samples=samples, seed=seed, threads=threads, pure=False)
    client.gather(futures)  # raises the first task's error
    return merge(case, folders, out, threads=0, history=history)
