"""tpdm.batch and python3 -m tpdm batch on a real Dask cluster (a LocalCluster of 2 worker processes):
the rows of tpdm batch, a worker lost during the batch, a row with a missing file, a row with warnings."""

import subprocess
import sys

import numpy as np
import pytest

import tpdm
from conftest import REPO, run_tpdm

distributed = pytest.importorskip("distributed")


def without_seconds(csv_text):
    """CSV lines without the seconds column (the only field that differs between runs)."""
    lines = csv_text.splitlines()
    at = lines[0].split(",").index("seconds")
    out = []
    for line in lines:
        import csv
        fields = next(csv.reader([line]))
        del fields[at]
        out.append(fields)
    return out


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    """Two references (Bimba, cow), noisy copies of each, another column, a missing file, a copy of the cow
    moved far away with a vertex that no face uses (two warnings, on line 9)."""
    d = tmp_path_factory.mktemp("batch")
    rows = ["reference,distorted,codec"]
    for name, source in (("bimba", REPO / "data" / "bimba.off"), ("cow", REPO / "tests" / "data" / "cow.off")):
        V, F = tpdm.read_mesh(source)
        tpdm.write_mesh(d / (name + ".ply"), V, F)
        for k in (1, 2, 3):
            Vn, Fn = tpdm.degrade((V, F), noise=0.001 * k, seed=k)
            tpdm.write_mesh(d / ("%s_%d.ply" % (name, k)), Vn, Fn)
            rows.append('%s.ply,%s_%d.ply,"noise, %d"' % (name, name, k, k))
    rows.append("bimba.ply,missing.ply,none")
    V, F = tpdm.read_mesh(REPO / "tests" / "data" / "cow.off")
    tpdm.write_mesh(d / "cow_moved.ply", np.vstack([V + 100 * np.ptp(V, axis=0), V[:1]]), F)
    rows.append("cow.ply,cow_moved.ply,moved")
    path = d / "pairs.csv"
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import Client, LocalCluster
    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(c)
    yield c, client
    client.close()
    c.close()


def test_the_rows_of_tpdm_batch(table, cluster):
    _, client = cluster
    command = run_tpdm("batch", table, "--metrics", "tpdm,rms", check=False)
    assert command[0] == 3  # a row failed, the others are there
    out = tpdm.batch(str(table), client=client, metrics=("tpdm", "rms"), threads=1)
    assert without_seconds(out.csv) == without_seconds(command[1])
    assert len(out) == 8 and out.failed == 1
    assert "missing.ply" in out[6]["error"]
    assert out[0]["codec"] == "noise, 1"
    assert out[0]["warnings"] == []
    moved = out[7]["warnings"]
    assert len(moved) == 2 and "do not look aligned" in moved[0] and "ignoring 1 vertex " in moved[1], moved
    assert " | ".join(moved) in out.csv
    # Each of the two references prepared once (a row on a worker that lacks its reference adds one).
    assert 2 <= out.prepared <= 2 + 7


def test_a_worker_lost_during_the_batch(table, cluster):
    c, client = cluster
    killed = []

    def on_row(i, row):
        if not killed:
            # The first row is done: a worker process dies; its tasks run again elsewhere.
            worker = next(iter(c.workers.values()))
            worker.process.process.kill()
            killed.append(i)

    out = tpdm.batch(str(table), client=client, threads=1, on_row=on_row)
    assert killed
    assert len(out) == 8
    assert [r["distorted"].rsplit("/", 1)[-1] for r in out] == [
        "bimba_1.ply", "bimba_2.ply", "bimba_3.ply", "cow_1.ply", "cow_2.ply", "cow_3.ply", "missing.ply",
        "cow_moved.ply"]
    assert all(r["tpdm"] is not None for r in out.rows[:6])
    expected = run_tpdm("batch", table, "--jsonl", "-", check=False)[1].splitlines()
    import json
    assert [r["tpdm"] for r in out.rows] == [json.loads(x)["tpdm"] for x in expected]


def test_python_m_tpdm_batch_gives_the_commands_rows(table, tmp_path):
    # Its own LocalCluster (no client given), as a user runs it.
    p = subprocess.run([sys.executable, "-m", "tpdm", "batch", str(table), "--csv", str(tmp_path / "out.csv"),
                        "--workers", "2"], capture_output=True, text=True)
    assert p.returncode == 3, p.stderr  # the missing file
    assert "pairs.csv:8: row skipped" in p.stderr
    code, command, command_err = run_tpdm("batch", table, check=False)
    assert without_seconds((tmp_path / "out.csv").read_text()) == without_seconds(command)
    # The same messages, each with its row's line.
    def messages(err):
        return sorted(x for x in err.splitlines() if x.startswith("tpdm: warning: "))
    assert messages(p.stderr) == messages(command_err)
    assert sum("pairs.csv:9: " in x for x in messages(p.stderr)) == 2, p.stderr


def test_a_row_that_fails_outside_the_library_keeps_its_line_in_both_outputs(table, monkeypatch):
    import csv
    import json
    from tpdm import _dask

    def boom(token, path, options):
        raise RuntimeError("boom")

    monkeypatch.setattr(_dask, "_prepared", boom)
    options = {"metrics": ("tpdm", "rms")}
    header = tpdm._tpdm.pair_csv_header(["codec"], options)
    results = _dask._rows_task("t", "bimba.ply", [("bimba_1.ply", ["x, y"], 2)], ["codec"], options)
    out = _dask.Batch(header, results)
    assert out.failed == 1
    rows = list(csv.DictReader(out.csv.splitlines()))
    assert len(rows) == 1 and len(next(csv.reader([out.csv.splitlines()[1]]))) == len(header.strip().split(","))
    assert rows[0]["reference"] == "bimba.ply" and rows[0]["codec"] == "x, y"
    assert rows[0]["error"] == "RuntimeError: boom" and rows[0]["tpdm"] == "" and rows[0]["warnings"] == ""
    line = json.loads(out.jsonl)
    assert line["line"] == 2 and line["error"] == "RuntimeError: boom" and line["tpdm"] is None
