#!/usr/bin/env python3
"""The Python module against the command on one pair (not a test; README "Python").

tpdm.compare on NumPy arrays against `tpdm compare` on the same files, interleaved: the module's time excludes
making the arrays (they are the user's), the command's includes reading its files (its only way in). Also the
peak memory of each. Usage: bench/bench_python.py REF DIST [--runs 5]
(the benchmark's 1M pair: /tmp/tpdm_bench/ref.ply /tmp/tpdm_bench/dist.ply after build/bench/tpdm_bench)."""

import argparse
import json
import pathlib
import resource
import statistics
import subprocess
import sys
import time

import tpdm

REPO = pathlib.Path(__file__).resolve().parents[1]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("ref")
    p.add_argument("dist")
    p.add_argument("--runs", type=int, default=5)
    a = p.parse_args()
    ref = tpdm.read_mesh(a.ref)
    dist = tpdm.read_mesh(a.dist)
    arrays_mb = sum(x.nbytes for x in ref + dist) / 1e6
    module, command, peaks = [], [], []
    for _ in range(a.runs):
        t = time.perf_counter()
        r = tpdm.compare(ref, dist)
        module.append(time.perf_counter() - t)
        t = time.perf_counter()
        out = subprocess.run(["/usr/bin/time", "-f", "%M", str(REPO / "build" / "tpdm"), "compare", "--json", "-q",
                              a.ref, a.dist], capture_output=True, text=True, check=True)
        command.append(time.perf_counter() - t)
        peaks.append(int(out.stderr.strip().splitlines()[-1]) / 1024)
        assert json.loads(out.stdout)["tpdm"] == r.tpdm, "not the same bits"
    python_peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    m, c = statistics.median(module), statistics.median(command)
    print(json.dumps({
        "vertices": int(ref[0].shape[0]), "tpdm": r.tpdm,
        "module_seconds": module, "command_seconds": command,
        "median_module": m, "median_command": c, "module_over_command": m / c,
        "arrays_mb": arrays_mb, "python_peak_mb": python_peak, "command_peak_mb": statistics.median(peaks),
    }, indent=2))


if __name__ == "__main__":
    sys.exit(main())
