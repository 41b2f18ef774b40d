"""The Python module tpdm (python/tpdm, python/tpdm_module.cpp): numbers bitwise those of the command,
arrays as files, meshes by duck typing, errors as exceptions, the GIL released."""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import tpdm
from conftest import BIMBA, COW, REPO, run_tpdm, tpdm_json

# What differs between two runs of the same comparison.
RUN_FIELDS = {"seconds", "stages", "threads"}


def same_numbers(a, b):
    """The fields of two JSON objects of compare, but those of the run (times) and the files' names."""
    for key in set(a) | set(b):
        if key in RUN_FIELDS:
            continue
        if key in ("reference", "distorted"):
            assert (a[key]["vertices"], a[key]["faces"]) == (b[key]["vertices"], b[key]["faces"])
            continue
        assert a.get(key) == b.get(key), key


def test_importable_from_any_folder_after_setup(tmp_path):
    # A fresh interpreter, another folder, no PYTHONPATH: the setup's tpdm.pth is what finds it.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    code = "import tpdm; print(tpdm.compare(%r, %r).tpdm)" % (str(BIMBA), str(BIMBA))
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "0.0"


def test_version_is_the_commands():
    assert run_tpdm("--version")[1].strip() == "tpdm " + tpdm.__version__


def test_numbers_are_bitwise_those_of_the_command(noisy_files):
    ref, noisy = noisy_files
    for metrics in ("tpdm", "tpdm,hausdorff,rms"):
        command = tpdm_json("compare", "--json", "--metrics", metrics, ref, noisy[1])
        module = tpdm.compare(str(ref), str(noisy[1]), metrics=metrics.split(","))
        assert module.tpdm == command["tpdm"]
        assert module.score == command["score"]
        assert module.ltpdm_p95 == command["ltpdm_p95"]
        assert module.ltpdm_max == command["ltpdm_max"]
        assert module.radius == command["radius"]
        same_numbers(module.to_dict(), command)
        if "distances" in command:
            assert module.distances == command["distances"]


def test_per_vertex_arrays_are_the_commands_per_vertex_csv(noisy_files, tmp_path):
    ref, noisy = noisy_files
    run_tpdm("compare", ref, noisy[0], "--per-vertex", tmp_path / "pv.csv")
    table = np.genfromtxt(tmp_path / "pv.csv", delimiter=",", names=True)
    r = tpdm.compare(ref, noisy[0])
    for name in ("ltpdm", "ltd", "rw_gamma", "rw_kappa", "distance"):
        assert np.array_equal(getattr(r, name), table[name]), name
    assert np.array_equal(r.weight * r.ltd, r.ltpdm)


def test_arrays_and_paths_give_the_same_result(noisy_files):
    ref, noisy = noisy_files
    from_files = tpdm.compare(ref, noisy[2])
    V, F = tpdm.read_mesh(ref)
    W, G = tpdm.read_mesh(noisy[2])
    assert V.dtype == np.float64 and V.shape[1] == 3 and F.dtype == np.int32 and F.shape[1] == 3
    from_arrays = tpdm.compare((V, F), (W, G))
    assert from_arrays.tpdm == from_files.tpdm
    assert np.array_equal(from_arrays.ltpdm, from_files.ltpdm)
    # int64 faces (trimesh's) and uint32 give the same mesh.
    assert tpdm.compare((V, F.astype(np.int64)), (W, G.astype(np.uint32))).tpdm == from_files.tpdm


class TrimeshLike:
    """What trimesh.Trimesh offers: .vertices (float64) and .faces (int64)."""

    def __init__(self, V, F):
        self.vertices = V
        self.faces = F.astype(np.int64)


class Open3DVector:
    """An Open3D Vector3dVector/Vector3iVector: converted by numpy.asarray."""

    def __init__(self, a):
        self._a = a

    def __array__(self, dtype=None):
        return self._a if dtype is None else self._a.astype(dtype)

    def __len__(self):
        return len(self._a)


class Open3DLike:
    """What open3d.geometry.TriangleMesh offers: .vertices and .triangles."""

    def __init__(self, V, F):
        self.vertices = Open3DVector(V)
        self.triangles = Open3DVector(F)


class PyVistaLike:
    """What pyvista.PolyData offers: .points (float32 by default) and .faces, [3, a, b, c, 3, ...] flat."""

    def __init__(self, V, F):
        self.points = V.astype(np.float32)
        self.faces = np.hstack([np.full((len(F), 1), 3), F]).ravel()


class MeshioLike:
    """What meshio.Mesh offers: .points and .cells_dict (cell type -> array)."""

    def __init__(self, V, cells):
        self.points = V
        self.cells_dict = cells


def test_mesh_objects_by_duck_typing(noisy_files):
    ref, noisy = noisy_files
    V, F = tpdm.read_mesh(ref)
    W, G = tpdm.read_mesh(noisy[0])
    expected = tpdm.compare(ref, noisy[0]).tpdm
    assert tpdm.compare(TrimeshLike(V, F), TrimeshLike(W, G)).tpdm == expected
    assert tpdm.compare(Open3DLike(V, F), Open3DLike(W, G)).tpdm == expected
    lines = np.array([[0, 1]])
    assert tpdm.compare(MeshioLike(V, {"triangle": F, "line": lines}), MeshioLike(W, {"triangle": G})).tpdm == expected
    V32, W32 = V.astype(np.float32).astype(np.float64), W.astype(np.float32).astype(np.float64)
    assert tpdm.compare(PyVistaLike(V, F), PyVistaLike(W, G)).tpdm == tpdm.compare((V32, F), (W32, G)).tpdm
    quads = PyVistaLike(V, F)
    quads.faces = np.concatenate([[4, 0, 1, 2, 3], quads.faces])
    with pytest.raises(tpdm.InputError, match="triangulate"):
        tpdm.compare(quads, ref)
    with pytest.raises(tpdm.InputError, match="quad"):
        tpdm.compare(MeshioLike(V, {"triangle": F, "quad": np.array([[0, 1, 2, 3]])}), ref)
    with pytest.raises(TypeError, match="a mesh is a path"):
        tpdm.compare(42, ref)
    scene = type("Scene", (), {"geometry": {}, "dump": lambda self, concatenate=False: None})()  # trimesh.Scene's
    with pytest.raises(TypeError, match="force='mesh'"):
        tpdm.compare(scene, ref)


def test_a_mesh_that_meshio_read_and_made():
    import meshio  # Debian's python3-meshio, installed by scripts/setup

    V, F = tpdm.read_mesh(COW)
    D = tpdm.degrade((V, F), noise=0.001)
    read = meshio.read(COW)
    assert tpdm.compare(read, D).tpdm == tpdm.compare((V, F), D).tpdm
    made = meshio.Mesh(V, [("triangle", F), ("line", np.array([[0, 1]]))])
    assert tpdm.compare(made, D).tpdm == tpdm.compare((V, F), D).tpdm
    with pytest.raises(tpdm.InputError, match="quad"):
        tpdm.compare(meshio.Mesh(V, [("triangle", F), ("quad", np.array([[0, 1, 2, 3]]))]), D)


def test_prepared_reference_gives_the_bits_of_compare(noisy_files):
    ref, noisy = noisy_files
    prepared = tpdm.PreparedReference(ref, metrics=("tpdm", "rms"))
    for d in noisy:
        a = prepared.compare(d)
        b = tpdm.compare(ref, d, metrics=("tpdm", "rms"))
        assert a.tpdm == b.tpdm and a.distances == b.distances
        assert np.array_equal(a.ltpdm, b.ltpdm)


def test_curvature_surface_distance_degrade_score_are_the_commands(noisy_files, tmp_path):
    ref, noisy = noisy_files
    kmin, kmax, dmin, dmax = tpdm.curvature(ref)
    table = np.genfromtxt(run_tpdm("curvature", ref)[1].splitlines(), delimiter=",", names=True)
    assert np.array_equal(kmin, table["kmin"]) and np.array_equal(kmax, table["kmax"])
    assert np.array_equal(dmin[:, 0], table["dmin_x"]) and np.array_equal(dmax[:, 2], table["dmax_z"])
    d = tpdm.surface_distance(ref, noisy[0], samples_per_face=3)
    command = tpdm_json("compare", "--json", "--metrics", "hausdorff,rms", "--samples-per-face", 3, ref, noisy[0])
    assert d == command["distances"]
    V, F = tpdm.degrade(ref, noise=0.002, quantize=10, seed=5)
    run_tpdm("degrade", ref, tmp_path / "d.ply", "--noise", 0.002, "--quantize", 10, "--seed", 5)
    W, G = tpdm.read_mesh(tmp_path / "d.ply")
    assert np.array_equal(V, W) and np.array_equal(F, G)
    assert tpdm.score(0.0) == pytest.approx(0.12714, abs=1e-5)
    assert tpdm.score(0.2) == tpdm.compare(ref, ref, score_b=11.47).score * 0 + tpdm.score(0.2, -1.14, 11.47)


def test_write_mesh_round_trip_and_atomic(tmp_path):
    V, F = tpdm.read_mesh(COW)
    for name in ("c.off", "c.obj", "c.ply"):
        tpdm.write_mesh(tmp_path / name, V, F)
        W, G = tpdm.read_mesh(tmp_path / name)
        assert np.array_equal(V, W) and np.array_equal(F, G)
    with pytest.raises(tpdm.OutputError):
        tpdm.write_mesh(tmp_path / "no" / "such" / "c.ply", V, F)
    assert not [p for p in os.listdir(tmp_path) if ".tpdm-" in p]


def test_arrays_of_any_exact_dtype_layout_and_byte_order_give_the_float64_arrays_bits():
    V, F = tpdm.read_mesh(COW)
    D = tpdm.degrade((V, F), noise=0.001)
    expected = tpdm.compare((V, F), D)
    W = np.zeros((len(V), 6))
    W[:, ::2] = V
    G = np.zeros((len(F), 6), dtype=np.int64)
    G[:, 1::2] = F
    same = {
        "Fortran order": (np.asfortranarray(V), np.asfortranarray(F)),
        "strided views": (W[:, ::2], G[:, 1::2]),
        "big-endian": (V.astype(">f8"), F.astype(">i4")),
        "uint16 faces": (V, F.astype(np.uint16)),
        "uint64 faces": (V, F.astype(np.uint64)),
        "lists": (V.tolist(), F.tolist()),
    }
    for what, mesh in same.items():
        r = tpdm.compare(mesh, D)
        assert r.tpdm == expected.tpdm and np.array_equal(r.ltpdm, expected.ltpdm), what
    # Narrower types are widened exactly: the bits of the same values in float64.
    widened = {
        "float32": V.astype(np.float32),
        "float16": V.astype(np.float16),
        "int32": np.round(V * 1000).astype(np.int32),
        "int64": np.round(V * 1000).astype(np.int64),
    }
    for what, v in widened.items():
        assert tpdm.compare((v, F), D).tpdm == tpdm.compare((v.astype(np.float64), F), D).tpdm, what


def test_each_bad_array_raises_and_none_crashes():
    V, F = tpdm.read_mesh(COW)
    bad = {
        "shape": (V[:, :2].copy(), F),
        "faces shape": (V, F[:, :2].copy()),
        "dtype": (V.astype(np.complex128), F),
        "faces dtype": (V, F.astype(np.float64)),
        "inexact integer": (np.where(np.arange(len(V))[:, None] == 5, 2**60, np.round(V).astype(np.int64)), F),
        "NaN": (np.where(np.arange(len(V))[:, None] == 7, np.nan, V), F),
        "index out of range": (V, np.where(F == F.max(), len(V), F)),
        "negative index": (V, np.where(F == 0, -1, F)),
        "empty": (V[:0], F[:0]),
        "no faces": (V, F[:0]),
    }
    if np.dtype(np.longdouble).itemsize > 8:  # float128 here; on some platforms longdouble is float64
        bad["rounded dtype"] = (V.astype(np.longdouble), F)
    messages = {}
    for what, (v, f) in bad.items():
        with pytest.raises(tpdm.InputError) as e:
            tpdm.compare((v, f), (V, F))
        assert isinstance(e.value, tpdm.Error) and isinstance(e.value, ValueError)
        assert "\n" not in str(e.value)
        messages[what] = str(e.value)
    assert "row 7 is not finite" in messages["NaN"]
    assert "out of range" in messages["index out of range"]
    assert "complex128" in messages["dtype"] and "integer dtype" in messages["faces dtype"]
    if "rounded dtype" in bad:
        assert "would be rounded" in messages["rounded dtype"]
    assert "row 5" in messages["inexact integer"] and "exactly" in messages["inexact integer"]
    with pytest.raises(TypeError, match="radius_ratio"):
        tpdm.compare(COW, COW, radius_ration=0.01)
    with pytest.raises(tpdm.UsageError, match="radius ratio"):
        tpdm.compare(COW, COW, radius_ratio=-1)
    with pytest.raises(tpdm.UsageError, match="did you mean 'hausdorff'"):
        tpdm.compare(COW, COW, metrics=("hausdorf",))
    with pytest.raises(tpdm.InputError, match="cannot open"):
        tpdm.compare("/no/such/file.off", COW)
    with pytest.raises(tpdm.UsageError):
        tpdm.compare(COW, COW, threads=5000)


def test_the_gil_is_released_while_the_library_computes():
    # A comparison in a thread; Python code in this one goes on meanwhile.
    V, F = tpdm.read_mesh(BIMBA)
    big = tpdm.degrade((V, F), noise=0.001)
    done = threading.Event()
    counts = []

    def work():
        for _ in range(3):
            tpdm.compare((V, F), big, radius_ratio=0.03)
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    n = 0
    while not done.is_set():
        n += 1
        if n % 1000 == 0:
            counts.append(time.perf_counter() - start)
    t.join()
    # Held for the whole computation, the GIL would have let this loop run a few switch intervals at most.
    assert n > 100000, n


def test_threads_option_gives_the_same_bits(noisy_files):
    ref, noisy = noisy_files
    assert tpdm.compare(ref, noisy[0], threads=1).tpdm == tpdm.compare(ref, noisy[0], threads=2).tpdm


def test_msdm2_and_fmpd_are_the_commands_with_their_maps():
    deformed = REPO / "tests" / "data" / "bimba_deformed.obj"
    expected = tpdm_json("compare", BIMBA, deformed, "--metrics", "msdm2,fmpd", "--json")
    r = tpdm.compare(str(BIMBA), str(deformed), metrics="msdm2,fmpd")
    assert r.tpdm is None
    assert r.msdm2 == expected["msdm2"]["msdm2"] and r.msdm2_reverse == expected["msdm2"]["reference_to_distorted"]
    assert r.fmpd == expected["fmpd"]["fmpd"] and r.fmpd_unclamped == expected["fmpd"]["unclamped"]
    assert r.to_dict()["msdm2"] == expected["msdm2"]
    assert abs(r.msdm2 - 0.390897) < 0.01 * 0.390897 and abs(r.fmpd - 0.324829) < 0.01 * 0.324829
    # The maps: MSDM2 per vertex of each side, pooled as the global value; FMPD's roughness of each mesh.
    assert r.msdm2_local.shape == (8857,) and r.msdm2_local_reverse.shape == (8857,)
    assert np.mean(r.msdm2_local ** 3) ** (1 / 3) == pytest.approx(r.msdm2, rel=1e-12)
    assert r.roughness_reference.shape == (8857,) and (r.roughness_distorted >= 0).all()
    # Their options are keywords too, checked.
    fewer = tpdm.compare(str(BIMBA), str(deformed), metrics="msdm2", msdm2_scales=1)
    assert fewer.msdm2 != r.msdm2
    alone = tpdm.compare(str(BIMBA), str(deformed), metrics="msdm2", msdm2_both_directions=False)
    assert alone.msdm2 == r.msdm2 and alone.msdm2_reverse is None and alone.msdm2_symmetric is None
    assert alone.msdm2_local_reverse is None
    with pytest.raises(tpdm.UsageError):
        tpdm.compare(str(BIMBA), str(deformed), metrics="fmpd", fmpd_exponent=0.0)
    with pytest.raises(TypeError, match="msdm2_scales"):
        tpdm.compare(str(BIMBA), str(deformed), metrics="msdm2", msdm2_scale=2)


def test_a_mesh_in_no_local_vertex_order_gives_the_numbers_and_maps_of_its_own_order(noisy_files):
    # Vertices shuffled (the same shuffle for both meshes, the triangles in their order): the library
    # renumbers the pair for its walks; every metric is that of the pair in its order to rounding, and
    # every map comes back in the shuffled order, from compare and from a prepared reference.
    ref, noisy = noisy_files
    V, F = tpdm.read_mesh(ref)
    W, G = tpdm.read_mesh(noisy[1])
    perm = np.random.default_rng(4).permutation(len(V))  # new -> old
    new = np.empty_like(perm)
    new[perm] = np.arange(len(V))
    shuffled_ref, shuffled_dist = (V[perm], new[F]), (W[perm], new[G])
    metrics = ("tpdm", "msdm2", "fmpd", "hausdorff", "rms")
    a = tpdm.compare((V, F), (W, G), metrics=metrics)
    b = tpdm.compare(shuffled_ref, shuffled_dist, metrics=metrics)
    c = tpdm.PreparedReference(shuffled_ref, metrics=metrics).compare(shuffled_dist)
    for r in (b, c):
        assert r.tpdm == pytest.approx(a.tpdm, rel=1e-12)
        assert r.msdm2 == pytest.approx(a.msdm2, rel=1e-12)
        assert r.msdm2_reverse == pytest.approx(a.msdm2_reverse, rel=1e-12)
        assert r.fmpd_unclamped == pytest.approx(a.fmpd_unclamped, rel=1e-12)
        assert r.distances["hausdorff"] == a.distances["hausdorff"]
        assert r.distances["rms"] == pytest.approx(a.distances["rms"], rel=1e-12)
        np.testing.assert_allclose(r.ltpdm, a.ltpdm[perm], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(r.msdm2_local, a.msdm2_local[perm], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(r.msdm2_local_reverse, a.msdm2_local_reverse[perm], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(r.roughness_reference, a.roughness_reference[perm], rtol=1e-9, atol=1e-12)
