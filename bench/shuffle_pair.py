#!/usr/bin/env python3
"""A pair as a tool that lists its vertices and triangles in another order would store it (not a test).

Both meshes get the same random permutation of their vertices and of their triangles (NumPy, a fixed seed),
of the kind of the benchmark's shuffled 1M pair (another permutation than its C++ one): for the figures of a
pair in no local order (docs/performance.md) at other sizes. Usage:
bench/shuffle_pair.py REF DIST OUT_REF OUT_DIST [--seed 17]"""

import argparse

import numpy as np

import tpdm


def main():
    p = argparse.ArgumentParser()
    for name in ("ref", "dist", "out_ref", "out_dist"):
        p.add_argument(name)
    p.add_argument("--seed", type=int, default=17)
    a = p.parse_args()
    (vr, fr), (vd, fd) = tpdm.read_mesh(a.ref), tpdm.read_mesh(a.dist)
    if vr.shape != vd.shape or not np.array_equal(fr, fd):
        raise SystemExit("shuffle_pair: the two meshes must have the same vertices and triangles")
    rng = np.random.default_rng(a.seed)
    perm = rng.permutation(len(vr))  # new -> old
    to_new = np.empty_like(perm)
    to_new[perm] = np.arange(len(perm))
    faces = to_new[fr[rng.permutation(len(fr))]]
    tpdm.write_mesh(a.out_ref, vr[perm], faces)
    tpdm.write_mesh(a.out_dist, vd[perm], faces)


if __name__ == "__main__":
    main()
