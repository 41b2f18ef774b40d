"""Shared fixtures of the Python tests: the built command, test meshes, a time bound."""

import json
import os
import pathlib
import signal
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
TPDM = REPO / "build" / "tpdm"
BIMBA = REPO / "data" / "bimba.off"
COW = REPO / "tests" / "data" / "cow.off"


def run_tpdm(*args, check=True):
    """The command's result: (exit code, stdout, stderr)."""
    p = subprocess.run([str(TPDM), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("tpdm %s: exit %d: %s" % (" ".join(map(str, args)), p.returncode, p.stderr))
    return p.returncode, p.stdout, p.stderr


def tpdm_json(*args):
    return json.loads(run_tpdm(*args)[1])


@pytest.fixture(autouse=True)
def time_bound():
    """No test may hang: each is stopped after five minutes."""
    def stop(signum, frame):
        raise TimeoutError("test took more than 300 s")
    old = signal.signal(signal.SIGALRM, stop)
    signal.alarm(300)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="session")
def noisy_files(tmp_path_factory):
    """Bimba and three noisy copies of it (amplitude 0.001 k) as binary PLY."""
    import tpdm
    d = tmp_path_factory.mktemp("noisy")
    V, F = tpdm.read_mesh(BIMBA)
    tpdm.write_mesh(d / "ref.ply", V, F)
    files = []
    for k in (1, 2, 3):
        Vn, Fn = tpdm.degrade((V, F), noise=0.001 * k, seed=k)
        tpdm.write_mesh(d / ("noisy_%d.ply" % k), Vn, Fn)
        files.append(d / ("noisy_%d.ply" % k))
    return d / "ref.ply", files
