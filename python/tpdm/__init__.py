"""tpdm: how visible is the difference between a reference triangle mesh and a processed one?

The Tensor-based Perceptual Distance Measure (Torkhani, Wang and Chassery, 2014), the classical Hausdorff
and RMS distances, on NumPy arrays, trimesh, Open3D, PyVista or meshio meshes, or files (OFF, OBJ, PLY, STL):

    import tpdm
    r = tpdm.compare("reference.ply", "processed.ply")   # or (V, F) pairs, or mesh objects
    r.tpdm, r.score, r.ltpdm                            # one number, its score, one value per vertex

Options are keyword arguments named after the command's long options (radius_ratio=0.005,
metrics=("tpdm", "hausdorff"), threads=2, ...); an unknown one is a TypeError that names it. Errors are
tpdm.Error and its subclasses, with the library's one-line message.
"""

import json

from . import _tpdm
from ._errors import Error, InputError, InsufficientMemoryError, OutputError, UsageError
from ._meshes import as_mesh

__version__ = _tpdm.version()

__all__ = [
    "Error", "InputError", "InsufficientMemoryError", "OutputError", "UsageError", "Result",
    "PreparedReference", "batch", "compare", "curvature", "degrade", "read_mesh", "score",
    "surface_distance", "write_mesh", "__version__",
]


class _Threads:
    """threads=N for one call: the library's thread count is set, then put back."""

    def __init__(self, options):
        self.threads = options.get("threads")

    def __enter__(self):
        if self.threads is not None:
            self.before = _tpdm.thread_count()
            _tpdm.set_thread_count(int(self.threads))

    def __exit__(self, *exc):
        if self.threads is not None:
            _tpdm.set_thread_count(self.before)


def _read_options(options):
    return options.get("format"), int(options.get("stream_limit", 4 << 30))


def _mesh(mesh, options, name="<arrays>"):
    fmt, limit = _read_options(options)
    return as_mesh(mesh, name, fmt, limit)


class Result:
    """What a comparison gave.

    tpdm, score, ltpdm_p95, ltpdm_max: the global distance (eq. 6), its psychometric score (eq. 7), the 95th
        percentile (local_percentile) and the maximum of LTPDM (None when tpdm is not among the metrics).
    ltpdm: one value per reference vertex (NumPy); ltd: eq. 2 before the roughness weights; rw_gamma,
        rw_kappa: the weights of eq. 4 (ltpdm = rw_gamma * rw_kappa * ltd); distance: to the matched point of
        the distorted surface.
    radius, epsilon: the curvature ball's radius and eq. 3's constant (absolute).
    distances: with metrics hausdorff or rms, the one-sided and symmetric values (a dict), else None.
    msdm2, msdm2_reverse, msdm2_symmetric: with metric msdm2, MEPP2's value (the distorted mesh's vertices
        matched onto the reference), the other direction and their mean; msdm2_local (per distorted vertex)
        and msdm2_local_reverse (per reference vertex).
    fmpd, fmpd_unclamped: with metric fmpd, min(1, 8 |R1 - R2|) and 8 |R1 - R2|; roughness_reference and
        roughness_distorted: the local roughness per vertex of each mesh.
    warnings: every warning, stages: seconds per stage, statistics: the spread of LTPDM.
    to_dict(): the same fields as `tpdm compare --json`.
    """

    def __init__(self, record):
        self._record = record
        self._dict = None
        self.tpdm = record.tpdm
        self.score = record.score
        self.ltpdm_p95 = record.ltpdm_p95
        self.ltpdm_max = record.ltpdm_max
        self.radius = record.radius
        self.epsilon = record.epsilon
        self.misprojected = record.misprojected
        self.warnings = list(record.warnings)
        self.distances = record.distances
        self.msdm2 = record.msdm2
        self.msdm2_reverse = record.msdm2_reverse
        self.msdm2_symmetric = record.msdm2_symmetric
        self.fmpd = record.fmpd
        self.fmpd_unclamped = record.fmpd_unclamped

    def _array(self, name):
        return self._record.per_vertex(name)

    ltpdm = property(lambda self: self._array("ltpdm"), doc="LTPDM per reference vertex")
    ltd = property(lambda self: self._array("ltd"), doc="eq. 2 before the weights, per reference vertex")
    rw_gamma = property(lambda self: self._array("rw_gamma"), doc="RW_gamma of eq. 4 per reference vertex")
    rw_kappa = property(lambda self: self._array("rw_kappa"), doc="RW_kappa of eq. 4 per reference vertex")
    weight = property(lambda self: None if self.tpdm is None else self.rw_gamma * self.rw_kappa,
                      doc="RW_gamma * RW_kappa per reference vertex")
    distance = property(lambda self: self._array("distance"), doc="distance to the matched point, per vertex")
    msdm2_local = property(lambda self: self._record.metric_per_vertex("msdm2"), doc="local MSDM2 per distorted vertex")
    msdm2_local_reverse = property(lambda self: self._record.metric_per_vertex("msdm2_reverse"),
                                   doc="local MSDM2 per reference vertex (the reference's vertices matched)")
    roughness_reference = property(lambda self: self._record.metric_per_vertex("roughness_reference"),
                                   doc="FMPD's local roughness per reference vertex")
    roughness_distorted = property(lambda self: self._record.metric_per_vertex("roughness_distorted"),
                                   doc="FMPD's local roughness per distorted vertex")

    def to_dict(self):
        """The fields of `tpdm compare --json` (a new dict each time)."""
        if self._dict is None:
            self._dict = self._record.json(-1)
        return json.loads(self._dict)

    @property
    def stages(self):
        return self.to_dict().get("stages", {})

    @property
    def statistics(self):
        return self.to_dict().get("statistics", {})

    def __repr__(self):
        if self.tpdm is None:
            return "tpdm.Result(distances=%r)" % (self.distances,)
        return "tpdm.Result(tpdm=%.6g, score=%.4f, ltpdm_p95=%.6g)" % (self.tpdm, self.score, self.ltpdm_p95)


def read_mesh(path, format=None, stream_limit=4 << 30):
    """(V, F): float64 (n, 3) vertices and int32 (m, 3) triangles of a mesh file ('-': standard input)."""
    m = _tpdm.Mesh.read(str(path), format, int(stream_limit))
    return m.vertices, m.faces


def write_mesh(path, vertices, faces=None, binary=True, format=None):
    """Writes a mesh (by the extension of path; format for '-'), atomically: the old file stays on a failure.

    write_mesh(path, V, F), write_mesh(path, (V, F)) or write_mesh(path, trimesh_object)."""
    mesh = as_mesh((vertices, faces) if faces is not None else vertices)
    mesh.write(str(path), bool(binary), format)


def compare(reference, distorted, **options):
    """TPDM of `distorted` against `reference` (paths, (V, F) pairs or mesh objects): a Result."""
    _tpdm.check_options(options)
    with _Threads(options):
        return Result(_tpdm.compare(_mesh(reference, options), _mesh(distorted, options), options))


class PreparedReference:
    """A reference prepared once (connectivity, curvature, roughness, Sec. 4.1) for many comparisons:
    PreparedReference(ref, **options).compare(d) gives the bits of compare(ref, d, **options)."""

    def __init__(self, reference, **options):
        self._options = options
        with _Threads(options):
            self._prepared = _tpdm.PreparedReference(_mesh(reference, options), options)

    def compare(self, distorted):
        with _Threads(self._options):
            return Result(self._prepared.compare(_mesh(distorted, self._options)))


def curvature(mesh, radius_ratio=0.005, axis_aligned_box=False, no_border_compensation=False, threads=None):
    """(kmin, kmax, dmin, dmax): eq. 1's curvature amplitudes (n,) and unit principal directions (n, 3)."""
    with _Threads({"threads": threads}):
        return _tpdm.curvature(as_mesh(mesh), float(radius_ratio), bool(axis_aligned_box),
                               not no_border_compensation)


def surface_distance(a, b, samples_per_face=10, seed=1, threads=None):
    """Hausdorff and RMS distances between two surfaces, as Metro computes them (a dict, the JSON's
    "distances")."""
    with _Threads({"threads": threads}):
        return _tpdm.surface_distance(as_mesh(a), as_mesh(b), int(samples_per_face), int(seed))


_DISTORTIONS = ("noise", "taubin", "quantize", "simplify")
_MODIFIERS = ("noise_direction", "region", "seed", "taubin_lambda", "taubin_mu", "quantize_grid")


def degrade(mesh, noise=None, taubin=None, quantize=None, simplify=None, **modifiers):
    """(V, F) of the mesh distorted as `tpdm degrade` does, in the order noise, taubin, quantize, simplify.

    noise=A (of the diagonal), taubin=iterations, quantize=bits, simplify=ratio; modifiers noise_direction,
    region ('all', 'smooth', 'rough'), seed, taubin_lambda, taubin_mu, quantize_grid ('axis', 'cube')."""
    for key in modifiers:
        if key not in _MODIFIERS:
            raise TypeError("degrade() got an unexpected keyword argument '%s'" % key)
    steps = []
    for kind, value in zip(_DISTORTIONS, (noise, taubin, quantize, simplify)):
        if value is not None:
            step = {"kind": kind, "value": value}
            step.update(modifiers)
            steps.append(step)
    if not steps:
        raise UsageError("degrade: give at least one of noise, taubin, quantize, simplify")
    out = _tpdm.degrade(as_mesh(mesh), steps)
    return out.vertices, out.faces


def score(x, score_a=-1.14, score_b=11.47):
    """The psychometric score of eq. 7, Phi(a + b x)."""
    return _tpdm.score(float(x), float(score_a), float(score_b))


def batch(pairs, client=None, scheduler=None, workers=2, **options):
    """Many pairs over Dask: the rows of `tpdm batch`, in the input's order (tpdm._dask)."""
    from ._dask import batch as _batch
    return _batch(pairs, client=client, scheduler=scheduler, workers=workers, **options)
