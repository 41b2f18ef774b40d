"""python3 -m tpdm batch PAIRS.csv [--scheduler ADDRESS] [--csv OUT] [--jsonl OUT]: tpdm batch on Dask.

The rows and columns of `tpdm batch`; with no --scheduler a LocalCluster of --workers processes runs on this
machine. On several machines that share the files: `dask scheduler` on one, `dask worker ADDRESS` on each,
then --scheduler ADDRESS here. Exit codes as tpdm batch: 0, 2 usage, 3 when a row failed.
"""

import argparse
import sys

from . import _tpdm
from ._errors import Error, UsageError

_FLOAT_OPTIONS = ("radius_ratio", "epsilon_ratio", "anisotropy_threshold", "weight_min", "weight_max",
                  "roughness_low", "roughness_high", "minkowski_p", "score_a", "score_b", "local_percentile")
_FLAGS = ("axis_aligned_box", "no_border_compensation", "no_component_fix", "weld")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m tpdm", description="tpdm's batches over a Dask cluster")
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("batch", help="many pairs from a CSV table (reference,distorted,...): one row each")
    b.add_argument("pairs", metavar="PAIRS", help="CSV with columns reference,distorted (others carried through)")
    b.add_argument("--scheduler", help="address of a Dask scheduler (default: a LocalCluster on this machine)")
    b.add_argument("--workers", type=int, default=2, help="worker processes of the LocalCluster (default 2)")
    b.add_argument("--csv", help="write the rows as CSV (- for standard output, the default)")
    b.add_argument("--jsonl", help="write the rows as JSON lines (- for standard output)")
    b.add_argument("--metrics", default="tpdm", help="any of tpdm,msdm2,fmpd,hausdorff,rms")
    b.add_argument("--samples-per-face", type=int, default=10, help="Hausdorff/RMS: points per triangle")
    b.add_argument("--threads", type=int, help="threads per worker (default: cores / workers for a LocalCluster)")
    b.add_argument("--quiet", "-q", action="store_true", help="no progress or summary on stderr")
    b.add_argument("--progress", action="store_true", help="a line per row on stderr")
    for name in _FLOAT_OPTIONS:
        b.add_argument("--" + name.replace("_", "-"), type=float, help=argparse.SUPPRESS)
    for name in _FLAGS:
        b.add_argument("--" + name.replace("_", "-"), action="store_true", help=argparse.SUPPRESS)
    a = parser.parse_args(argv)
    options = {"metrics": a.metrics, "samples_per_face": a.samples_per_face}
    if a.threads is not None:
        options["threads"] = a.threads
    for name in _FLOAT_OPTIONS:
        if getattr(a, name) is not None:
            options[name] = getattr(a, name)
    for name in _FLAGS:
        if getattr(a, name):
            options[name] = True
    csv = a.csv if a.csv or a.jsonl else "-"
    if csv == "-" and a.jsonl == "-":
        print("tpdm: usage error: --csv - and --jsonl - both print to standard output", file=sys.stderr)
        return 2
    try:
        from ._dask import batch
        out = batch(a.pairs, scheduler=a.scheduler, workers=a.workers, progress=a.progress and not a.quiet, **options)
        if csv:
            _tpdm.write_text(csv, out.csv)
        if a.jsonl:
            _tpdm.write_text(a.jsonl, out.jsonl)
    except UsageError as e:
        print("tpdm: usage error: %s" % e, file=sys.stderr)
        return 2
    except Error as e:
        print("tpdm: error: %s" % e, file=sys.stderr)
        return 3 if "cannot write" not in str(e) else 4
    if not a.quiet:
        for row in out.rows:
            if row.get("error"):
                print("tpdm: warning: %s:%s: row skipped: %s" % (a.pairs, row.get("line"), row["error"]), file=sys.stderr)
            for w in row.get("warnings", []):
                print("tpdm: warning: %s:%s: %s" % (a.pairs, row.get("line"), w), file=sys.stderr)
        print("tpdm batch: %d rows, %d computed, %d failed" % (len(out), len(out) - out.failed, out.failed),
              file=sys.stderr)
    return 3 if out.failed else 0


if __name__ == "__main__":
    sys.exit(main())
