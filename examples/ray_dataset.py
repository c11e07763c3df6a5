"""Builds the data set `fuzzyface dataset` builds, with Ray Data: each
shard is one task (`map_batches` over the shard indices), written through
the Python package, so shard I of K is the same file whichever worker of
whichever machine makes it.

    python examples/ray_dataset.py --count 100000 --seed 7 --shards 64 --out /data/faces
    python examples/ray_dataset.py ... --address ray://head:10001   # a real cluster

On a cluster every worker needs the `fuzzyface` wheel installed and `--out`
on storage every worker writes to (a shared file system); Ray schedules
the shards, and each task renders its shard on the one CPU Ray gives it.
"""

import argparse
import os

import numpy as np
import ray

import fuzzyface


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, required=True, help="samples in the whole data set")
    p.add_argument("--seed", type=int, required=True, help="the data set's seed")
    p.add_argument("--shards", type=int, required=True, help="how many shards (K)")
    p.add_argument("--out", required=True, help="the directory the shards go into")
    p.add_argument("--size", type=int, default=256, help="image size in pixels")
    p.add_argument("--address", default=None, help="a Ray cluster's address (default: start a local one)")
    p.add_argument("--workers", type=int, default=os.cpu_count(), help="CPUs of the local cluster")
    a = p.parse_args()
    # Each task renders on the one CPU Ray gives it (fuzzyface's renderer
    # would otherwise take every core of the machine for each task).
    env = {"env_vars": {"RAYON_NUM_THREADS": "1"}}
    if a.address:
        ray.init(address=a.address, runtime_env=env)
    else:
        ray.init(num_cpus=a.workers, include_dashboard=False, log_to_driver=False, runtime_env=env)
    out = os.path.abspath(a.out)

    def build(batch):
        tars = [fuzzyface.dataset(a.count, a.seed, out, shard=(int(i), a.shards), size=a.size) for i in batch["id"]]
        return {"tar": np.array(tars)}

    shards = ray.data.range(a.shards, override_num_blocks=a.shards)
    written = shards.map_batches(build, batch_size=1, num_cpus=1).take_all()
    for row in sorted(written, key=lambda r: r["tar"]):
        print(row["tar"])
    ray.shutdown()


if __name__ == "__main__":
    main()
