#!/usr/bin/env python3
"""Many pairs: tpdm batch against python3 -m tpdm batch on a LocalCluster (not a test; README "Python").

Makes 10 distorted copies of each of the given reference meshes (noise and quantization of several
strengths), writes the pair table, then times, interleaved: `tpdm batch` (one process, all threads), the
Dask batch with 2 worker processes of 1 thread each and with 1 worker of 2 threads (the difference to
`tpdm batch` per pair is Dask's overhead); the start of a LocalCluster is timed apart.
Usage: bench/bench_batch.py MESH [MESH ...] [--dir /tmp/tpdm_batch] [--runs 2]"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

import tpdm

REPO = pathlib.Path(__file__).resolve().parents[1]
TPDM = str(REPO / "build" / "tpdm")


def make_pairs(meshes, folder):
    folder.mkdir(parents=True, exist_ok=True)
    rows = ["reference,distorted,distortion"]
    for m in meshes:
        name = pathlib.Path(m).stem
        V, F = tpdm.read_mesh(m)
        ref = folder / (name + ".ply")
        tpdm.write_mesh(ref, V, F)
        for k, (kind, value) in enumerate([("noise", a) for a in (0.0005, 0.001, 0.002, 0.003, 0.005)] +
                                          [("quantize", b) for b in (8, 9, 10, 11, 12)]):
            Vd, Fd = tpdm.degrade((V, F), **{kind: value}, seed=k + 1)
            d = folder / ("%s_%s_%s.ply" % (name, kind, value))
            tpdm.write_mesh(d, Vd, Fd)
            rows.append("%s,%s,%s %s" % (ref.name, d.name, kind, value))
    table = folder / "pairs.csv"
    table.write_text("\n".join(rows) + "\n")
    return table, len(rows) - 1


def timed(cmd):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t


def main():
    p = argparse.ArgumentParser()
    p.add_argument("meshes", nargs="+")
    p.add_argument("--dir", default="/tmp/tpdm_batch")
    p.add_argument("--runs", type=int, default=2)
    a = p.parse_args()
    table, n = make_pairs(a.meshes, pathlib.Path(a.dir))
    py = sys.executable
    t0 = time.perf_counter()
    from dask.distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    start = time.perf_counter() - t0
    client.close()
    cluster.close()
    runs = {"tpdm batch": [], "dask 2 workers x 1 thread": [], "dask 1 worker x 2 threads": []}
    for _ in range(a.runs):
        runs["tpdm batch"].append(timed([TPDM, "batch", str(table), "--csv", a.dir + "/c.csv", "-q"]))
        runs["dask 2 workers x 1 thread"].append(
            timed([py, "-m", "tpdm", "batch", str(table), "--csv", a.dir + "/d2.csv", "--workers", "2", "-q"]))
        runs["dask 1 worker x 2 threads"].append(
            timed([py, "-m", "tpdm", "batch", str(table), "--csv", a.dir + "/d1.csv", "--workers", "1", "--threads", "2", "-q"]))
    med = {k: statistics.median(v) for k, v in runs.items()}
    print(json.dumps({
        "pairs": n, "references": len(a.meshes),
        "vertices": [int(tpdm.read_mesh(m)[0].shape[0]) for m in a.meshes],
        "seconds": runs, "median_seconds": med,
        "pairs_per_second": {k: n / v for k, v in med.items()},
        "local_cluster_start_seconds": start,
        "dask_overhead_per_pair_seconds": (med["dask 1 worker x 2 threads"] - start - med["tpdm batch"]) / n,
    }, indent=2))


if __name__ == "__main__":
    sys.exit(main())
