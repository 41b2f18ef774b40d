"""Batches beyond one machine, on Dask.

The rows are those of `tpdm batch` (the library writes each row's CSV and JSON text, so both tools give the
same columns and numbers). A task is a chunk of up to CHUNK rows of one reference; a worker process keeps
the references it prepared (an LRU cache, up to 4M vertices in all), so each reference is prepared once per
worker that runs its rows, not once per row. Tasks have no dependencies between them: nothing moves between
workers (Dask 2022.12's transfers of task results from a worker that died could stall a batch), and a worker
that dies only loses its running chunks, which Dask runs again on the others: the batch still gives every
row. Files are read by the workers by path (a shared file system).
"""

import collections
import json
import os
import sys
import threading
import uuid

from . import _tpdm

# The references prepared in this worker process: token -> _tpdm.FileReference, the least recently used
# dropped once they hold more than _CACHE_VERTICES vertices in all (a prepared reference takes about
# 0.3 GB per million vertices; the last one is always kept).
_CACHE = collections.OrderedDict()
_CACHE_VERTICES = 4_000_000
_LOCK = threading.Lock()


def _prepared(token, path, options):
    """The reference of `token`, prepared here if this process lacks it; (reference, prepared here)."""
    with _LOCK:
        ref = _CACHE.get(token)
        if ref is not None:
            _CACHE.move_to_end(token)
            return ref, False
    ref = _tpdm.FileReference(path, options)
    with _LOCK:
        _CACHE[token] = ref
        while len(_CACHE) > 1 and sum(r.vertices for r in _CACHE.values()) > _CACHE_VERTICES:
            _CACHE.popitem(last=False)
    return ref, True


def _apply_threads(options):
    threads = options.get("threads")
    if threads is not None:
        _tpdm.set_thread_count(int(threads))


CHUNK = 16  # rows of one reference per task, at most


def _rows_task(token, path, rows, extra_columns, options):
    """[(csv line, json line, ok, prepared here)] for rows [(distorted, extra, line)] of one reference."""
    _apply_threads(options)
    out = []
    for distorted, extra, line in rows:
        try:
            ref, here = _prepared(token, path, options)
            csv, js, ok = ref.row(distorted, list(extra), list(extra_columns), int(line))
            out.append((csv, js, ok, here))
        except Exception as e:  # an unexpected failure is the row's error, not the batch's (in both outputs)
            csv, js = _tpdm.failed_row(path, distorted, list(extra), list(extra_columns), int(line),
                                       "%s: %s" % (type(e).__name__, e), options)
            out.append((csv, js, False, False))
    return out


class Batch:
    """The rows of a batch, in the input's order.

    rows: one dict per row (the JSON lines of `tpdm batch --jsonl`); csv, jsonl: the text `tpdm batch` writes;
    failed: rows with an error; prepared: how many times a reference was read and prepared in all (the number
    of references when each was prepared once)."""

    def __init__(self, header, results):
        self.csv = header + "".join(r[0] for r in results)
        self.jsonl = "".join(r[1] for r in results)
        self.rows = [json.loads(r[1]) for r in results]
        self.failed = sum(1 for r in results if not r[2])
        self.prepared = 0

    def __len__(self):
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def __getitem__(self, i):
        return self.rows[i]


def _pair_rows(pairs):
    """(extra columns, [(reference, distorted, extra, line)]) from a table's path or a list of pairs."""
    if isinstance(pairs, (str, os.PathLike)):
        extra_columns, rows = _tpdm.read_pair_table(os.fspath(pairs))
        return list(extra_columns), [tuple(r) for r in rows]
    pairs = list(pairs)
    extra_columns = []
    for p in pairs:
        if isinstance(p, dict):
            for k in p:
                if k not in ("reference", "distorted") and k not in extra_columns:
                    extra_columns.append(k)
    rows = []
    for i, p in enumerate(pairs):
        if isinstance(p, dict):
            rows.append((os.fspath(p["reference"]), os.fspath(p["distorted"]),
                         [str(p.get(k, "")) for k in extra_columns], 0))
        else:
            ref, dist = p
            rows.append((os.fspath(ref), os.fspath(dist), [""] * len(extra_columns), 0))
    return extra_columns, rows


def batch(pairs, client=None, scheduler=None, workers=2, progress=False, on_row=None, **options):
    """The rows of `tpdm batch` for `pairs`: a table's path (CSV with reference, distorted and any other
    columns) or a list of (reference, distorted) pairs or of dicts with those keys and others.

    client: a dask.distributed.Client; scheduler: the address of one ("tcp://host:8786"); with neither, a
    LocalCluster of `workers` worker processes on this machine is started for the call (each using
    cores // workers threads unless threads= says otherwise). on_row(i, row) is called as row i is done.
    Other keywords are the metric's options, as for tpdm.compare (metrics=, radius_ratio=, ...)."""
    from dask.distributed import Client, LocalCluster, as_completed

    _tpdm.check_options(options)
    extra_columns, rows = _pair_rows(pairs)
    header = _tpdm.pair_csv_header(list(extra_columns), options)
    cluster = None
    own_client = False
    if client is None:
        if scheduler is not None:
            client = Client(scheduler)
        else:
            cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
            options.setdefault("threads", max(1, (os.cpu_count() or 1) // int(workers)))
        own_client = True
    try:
        run = uuid.uuid4().hex[:12]
        tokens = {}
        by_reference = collections.OrderedDict()  # reference -> its row indices
        for i, (ref, _, _, _) in enumerate(rows):
            if ref not in tokens:
                tokens[ref] = "tpdm-ref-%s-%d" % (run, len(tokens))
                by_reference[ref] = []
            by_reference[ref].append(i)
        # Chunks of at most CHUNK rows, and at least one per worker when a reference has enough rows.
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        chunks = {}
        for ref, indices in by_reference.items():
            size = max(1, min(CHUNK, -(-len(indices) // n_workers)))
            chunks[ref] = [indices[k:k + size] for k in range(0, len(indices), size)]
        futures, parts_of = [], {}
        for r, (ref, parts) in enumerate(chunks.items()):
            for k, part in enumerate(parts):
                f = client.submit(_rows_task, tokens[ref], ref, [(rows[i][1], rows[i][2], rows[i][3]) for i in part],
                                  extra_columns, options, key="tpdm-rows-%s-%d-%d" % (run, r, k), pure=False)
                futures.append(f)
                parts_of[f.key] = part
        results = [None] * len(rows)
        done = 0
        for f in as_completed(futures):
            part = parts_of[f.key]
            for i, r in zip(part, f.result()):
                results[i] = r
                done += 1
                if progress:
                    print("tpdm batch: [%d/%d] %s" % (done, len(rows), rows[i][1]), file=sys.stderr, flush=True)
                if on_row is not None:
                    on_row(i, json.loads(r[1]))
        out = Batch(header, results)
        out.prepared = sum(1 for r in results if r[3])
        return out
    finally:
        if own_client:
            client.close()
        if cluster is not None:
            cluster.close()
