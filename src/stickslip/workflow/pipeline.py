"""What the Snakemake rules do, as plain functions (the jobs' command, :mod:`.job`, only adapts).

Everything is driven by the registry of scene kinds
(:mod:`stickslip.workflow.registry`): :func:`plan` lists the datasets, chunks,
figures and tables a resolved config asks for; the functions below compute,
reduce, draw and tabulate them.  Every dataset carries its scene's settings
hash (``config_hash``) and every consumer checks it
(:func:`~stickslip.workflow.registry.check_settings_hash`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from stickslip.model import io
from stickslip.model.progress import progress_bar
from .registry import (ConfigError, StaleDatasetError, check_settings_hash, data_settings,
                       kind_of, resolve_config, scene_settings, settings_hash)

__all__ = ["ConfigError", "StaleDatasetError", "resolve_config", "plan", "Plan",
           "DatasetPlan", "FigurePlan", "compute_dataset", "compute_chunk", "reduce_chunks",
           "plot_figure", "write_tables", "open_scene_dataset", "n_chunks", "chunk_slice",
           "run_points", "run_scene"]


# ---------------------------------------------------------------------------
# where a job's time goes (logged by stickslip.workflow.support at a job's end)
# ---------------------------------------------------------------------------

#: wall and CPU seconds of this process inside the scene kinds' compute steps:
#: ``"solver"`` for kinds that run the solver (and the classifier), ``"analytic"``
#: for the analytic maps
TIME_INSIDE = {"solver": [0.0, 0.0], "analytic": [0.0, 0.0]}


class _inside:
    def __init__(self, kind):
        self.acc = TIME_INSIDE["solver" if kind.needs_solver else "analytic"]

    def __enter__(self):
        self.t = (time.perf_counter(), time.process_time())

    def __exit__(self, *exc):
        self.acc[0] += time.perf_counter() - self.t[0]
        self.acc[1] += time.process_time() - self.t[1]
        return False


# ---------------------------------------------------------------------------
# the plan: every file a config asks for
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class DatasetPlan:
    id: str
    scene: str
    part: str
    kind: str
    path: str          # relative to the results root
    chunked: bool
    needs_solver: bool
    settings: dict     # the data settings (what the dataset depends on), keys sorted
    hash: str
    n_points: int = 0


@dataclass(frozen=True)
class FigurePlan:
    id: str
    scene: str
    suffix: str
    datasets: tuple    # dataset ids, one per part the figure reads
    parts: tuple
    settings: dict     # the scene's full resolved settings
    caption: str


@dataclass(frozen=True)
class TablePlan:
    scene: str
    datasets: tuple
    parts: tuple
    settings: dict
    caption: str
    path: str          # the tables folder, relative to the results root


@dataclass(frozen=True)
class Plan:
    config: dict
    datasets: dict
    figures: dict
    tables: dict

    def chunk_files(self, dataset_id):
        d = self.datasets[dataset_id]
        n = n_chunks(self.config, d.n_points)
        return [f"data/chunks/{d.scene}/{d.part}_{i:04d}.nc" for i in range(n)]

    def scene_datasets(self, scene):
        """``{part: dataset id}`` of a scene."""
        return dataset_ids_of(self.config, scene)

    def targets(self):
        out = []
        for f in self.figures.values():
            out += [f"figures/{f.id}.{ext}" for ext in self.config["figure_formats"]]
        out += [t.path for t in self.tables.values()]
        return out

    def kernel_families(self):
        """The kernel families beyond the base model's that the config's scenes run
        (``SceneKind.kernels``): a subset of ``{"extended", "baselines", "records", "pwl"}``."""
        return frozenset().union(*(kind_of(s).kernels(s)
                                   for s in self.config["scenes"].values()))

    def manifest(self):
        """Scene -> kind, settings hash and dataset files (for the archive)."""
        out = {}
        for scene, s in self.config["scenes"].items():
            out[scene] = {"kind": s["kind"], "settings_hash": settings_hash(s),
                          "data": [self.datasets[i].path for i in
                                   dataset_ids_of(self.config, scene).values()],
                          "figures": [f"figures/{f.id}.{ext}" for f in self.figures.values()
                                      if f.scene == scene
                                      for ext in self.config["figure_formats"]],
                          "tables": [t.path for t in self.tables.values() if t.scene == scene]}
        return out


def dataset_ids_of(config, scene):
    """``{part: dataset id}`` of one scene of a resolved config."""
    s = config["scenes"][scene]
    kind = kind_of(s)
    return {p: kind.dataset_name(scene, s, p) for p in kind.parts(s)}


def plan(config):
    """Everything a config asks for: datasets (with their chunking), figures, tables.

    ``config`` is resolved first (:func:`resolve_config`); nothing touches the disk.

    Raises
    ------
    ConfigError
        If the config is invalid, or two scenes share a dataset with different settings.
    """
    config = resolve_config(config)
    datasets, figures, tables = {}, {}, {}
    for scene, s in config["scenes"].items():
        kind = kind_of(s)
        ids = dataset_ids_of(config, scene)
        for part, did in ids.items():
            group = kind.group
            d = DatasetPlan(id=did, scene=scene, part=part, kind=s["kind"],
                            path=f"data/{group}/{did}.nc", chunked=kind.chunked,
                            needs_solver=kind.needs_solver, settings=data_settings(s),
                            hash=settings_hash(s),
                            n_points=_n_points(kind, s, part) if kind.chunked else 0)
            if did in datasets:
                if datasets[did].hash != d.hash:
                    raise ConfigError(f"config key scenes.{scene}: its dataset {did} is also "
                                      f"written by scene {datasets[did].scene} with other "
                                      f"settings")
                continue
            datasets[did] = d
        for spec in kind.figures:
            fid = f"{scene}{spec.suffix}"
            parts = tuple(p for p in spec.parts(s) if p in ids)
            dids = tuple(ids[p] for p in parts)
            # datasets of other scenes a figure draws over (``extra["figure_inputs"]``:
            # (scene, settings, config) -> {label: (other scene, its part)}; it raises
            # ConfigError for a bad reference)
            links = kind.extra.get("figure_inputs")
            for label, (other, opart) in (links(scene, s, config) if links else {}).items():
                parts += (label,)
                dids += (dataset_ids_of(config, other)[opart],)
            figures[fid] = FigurePlan(id=fid, scene=scene, suffix=spec.suffix,
                                      datasets=dids, parts=parts,
                                      settings=s, caption=caption_of(scene, s, spec))
        if kind.tables is not None:
            parts = tuple(ids)
            tables[scene] = TablePlan(scene=scene, datasets=tuple(ids[p] for p in parts),
                                      parts=parts, settings=s,
                                      caption=kind.tables_caption or kind.caption,
                                      path=f"tables/{scene}")
    return Plan(config=config, datasets=datasets, figures=figures, tables=tables)


def _n_points(kind, settings, part):
    grid = kind.grid(settings, part)
    return int(next(iter(grid.values())).size) if grid else 0


def caption_of(scene, settings, spec=None):
    """A figure's caption: the kind's text and the scene's fixed parameters."""
    kind = kind_of(settings)
    text = (spec.caption if spec is not None and spec.caption else None) or kind.caption
    params = ", ".join(f"{k} = {settings[k]:g}" for k in ("a", "Omega", "eta")
                       if isinstance(settings.get(k), float))
    return f"{scene}: {text}" + (f" Parameters: {params}." if params else "")


# ---------------------------------------------------------------------------
# single-job datasets
# ---------------------------------------------------------------------------

def _attrs(title, scene, settings, history):
    attrs = io.cf_attrs(title, scene=scene, config=data_settings(settings), history=history)
    attrs["scene_kind"] = settings["kind"]
    if "comment" in kind_of(settings).extra:  # e.g. a kind in physical units
        attrs["comment"] = kind_of(settings).extra["comment"]
    return attrs


def compute_dataset(config, scene, part="main", log=None):
    """Compute a single-job dataset of a scene; returns its CF Dataset (not yet written).

    Raises
    ------
    ConfigError
        If the scene is unknown or its kind is chunked.
    """
    s = scene_settings(config, scene)
    kind = kind_of(s)
    if kind.chunked:
        raise ConfigError(f"scene {scene}: kind {kind.name} is computed in chunks")
    with _inside(kind):
        ds = kind.compute(scene, s, part, log or (lambda msg: None))
    ds.attrs.update(_attrs(f"stickslip scene {scene}: {kind.name}", scene, s,
                           f"compute {scene} ({part})"))
    return ds


# ---------------------------------------------------------------------------
# chunked sweeps
# ---------------------------------------------------------------------------

def n_chunks(config, n_points):
    return max(1, math.ceil(n_points / int(config.get("chunk_size", 250))))


def chunk_slice(config, n_points, index):
    cs = int(config.get("chunk_size", 250))
    return slice(index * cs, min((index + 1) * cs, n_points))


def _bar_reporter(bar):
    """A ``report(label, done, total, t0)`` callback that moves a progress bar to ``done``."""
    def report(label, done, total, t0):
        bar.update(done - bar.n)
    return report


def run_points(scene, settings, part, points, *, threads=1, first=0, label=None,
               progress=None):
    """Run a chunked kind's ``compute_points`` over flat ``points`` in sub-batches.

    With ``threads > 1`` and more than one sub-batch, ``threads`` Python threads
    take the sub-batches, each on one numba thread with the GIL released in
    the kernel: the classifier's numpy part of one sub-batch then overlaps
    with the kernels of the others (numba's own threads run only the kernel).
    Sub-batch ``j`` of ``m`` holds points ``j, j + m, j + 2 m, ...``: on a grid,
    where cost varies smoothly, every sub-batch then costs about the same.
    Results do not depend on the sub-batches or the thread count (each point
    is independent).  Returns the Dataset along ``point`` (indices from
    ``first``), in the order of ``points``.
    """
    import xarray as xr

    kind = kind_of(settings)
    n = int(next(iter(points.values())).size)
    threads = max(1, int(threads or 1))
    # at most 1024 points a sub-batch (the classifier is vectorised over them;
    # 512 on a pool, for balance), and one sub-batch per thread at least
    n_sub = max(-(-n // (1024 if threads == 1 else 512)), min(threads, -(-n // 128)), 1)
    pool = threads > 1 and n_sub > 1

    def piece(j):
        idx = np.arange(j, n, n_sub)
        with _inside(kind):
            ds = kind.compute_points(scene, settings, part,
                                     {k: v[idx] for k, v in points.items()}, 1 if pool else threads)
        return ds.assign_coords(point=("point", first + idx,
                                       {"long_name": "index of the point in the flattened "
                                                     "grid", "units": "1"}))

    t0 = time.time()
    bar = progress_bar(n, label or scene, None if progress is None else False,
                       unit="point")
    report = progress or _bar_reporter(bar)
    pieces = []
    with bar:
        _run_pieces(piece, n_sub, pool, threads, pieces, report, label or scene, n, t0)
    if len(pieces) == 1:
        return pieces[0]
    ds = xr.concat(pieces, dim="point", join="outer", combine_attrs="override",
                   fill_value=kind.extra.get("fill_values", {}))
    return ds.sortby("point")


def _run_pieces(piece, n_sub, pool, threads, pieces, report, label, n, t0):
    """Run the sub-batches ``piece(j)`` (on a thread pool when ``pool``) into ``pieces``."""
    if pool:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=min(threads, n_sub)) as ex:
            futures = [ex.submit(piece, j) for j in range(n_sub)]
            try:
                for fut in futures:
                    pieces.append(fut.result())
                    report(label, sum(p.sizes["point"] for p in pieces), n, t0)
            except BaseException:
                for fut in futures:
                    fut.cancel()  # a failed sub-batch stops the chunk: no more starts
                raise
    else:
        for j in range(n_sub):
            pieces.append(piece(j))
            report(label, sum(p.sizes["point"] for p in pieces), n, t0)


def compute_chunk(config, scene, index, *, part="main", threads=1, log=None, progress=None):
    """Run chunk ``index`` of a chunked scene; returns its CF Dataset (not yet written).

    Raises
    ------
    ConfigError
        If the scene is not chunked or ``index`` lies beyond its grid.
    """
    s = scene_settings(config, scene)
    kind = kind_of(s)
    if not kind.chunked:
        raise ConfigError(f"scene {scene}: kind {kind.name} is not chunked")
    grid = kind.grid(s, part)
    n = int(next(iter(grid.values())).size)
    sl = chunk_slice(config, n, index)
    if sl.start >= n:
        raise ConfigError(f"chunk {index} of {scene}/{part} is beyond the grid ({n} points)")
    sub = {k: v[sl] for k, v in grid.items()}
    t0 = time.time()
    label = f"{scene}/{part} chunk {index}"
    ds = run_points(scene, s, part, sub, threads=threads, first=sl.start, label=label,
                        progress=progress)
    ds.attrs.update(_attrs(f"stickslip scene {scene}: {kind.name} chunk {index} ({part})",
                           scene, s, f"compute_chunk {scene} {part} {index}"))
    ds.attrs["chunk_index"] = index
    ds.attrs["part"] = part
    if log:
        log(f"{label}: {sl.stop - sl.start} points in {time.time() - t0:.2f}s with "
            f"{threads} threads")
    return ds


def dask_context(config):
    """Context manager selecting the dask scheduler from ``config['dask']``."""
    import contextlib

    import dask

    d = config.get("dask") or {}
    sched = d.get("scheduler", "threads")
    workers = int(d.get("workers", 2))
    if sched in ("threads", "synchronous", "processes"):
        return dask.config.set(scheduler=sched, num_workers=workers)
    if sched == "local_cluster":
        @contextlib.contextmanager
        def cm():
            from distributed import Client, LocalCluster

            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=False,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                yield client
        return cm()

    @contextlib.contextmanager
    def remote():
        from distributed import Client

        with Client(sched) as client:
            yield client
    return remote()


def reduce_chunks(config, scene, chunk_paths, *, part="main", log=None):
    """Combine a sweep's chunk files with ``open_mfdataset`` and build the scene dataset.

    Every chunk is verified first (readable, CF attributes, checksum, its
    scene and settings hash); a corrupt chunk is set aside (``*.corrupt``) so
    that the next run recomputes it, and the reduce fails naming the file.

    Raises
    ------
    stickslip.model.io.CorruptDatasetError
        A chunk is corrupt, belongs to another scene or the chunks do not cover the grid.
    StaleDatasetError
        A chunk was computed from other settings than the scene's current ones.
    """
    import xarray as xr

    s = scene_settings(config, scene)
    kind = kind_of(s)
    paths = sorted(str(p) for p in chunk_paths)
    for p in paths:
        try:
            io.verify_file(p)
        except io.CorruptDatasetError as exc:
            # never combine a corrupt chunk: set it aside so the next run recomputes it
            io.quarantine_corrupt([p], log=log)
            raise io.CorruptDatasetError(f"{exc}; set aside as {Path(p).name}.corrupt, run "
                                         f"the workflow again to recompute it") from exc
        with io.open_checked(p) as d:
            if d.attrs.get("scene") != scene:
                raise io.CorruptDatasetError(f"{p}: belongs to scene {d.attrs.get('scene')!r}")
            check_settings_hash(d.attrs, scene, s, p)
    expected = _n_points(kind, s, part)
    with dask_context(config):
        ds = xr.open_mfdataset(paths, combine="nested", concat_dim="point", engine="netcdf4",
                               data_vars="minimal", coords="minimal", compat="override",
                               join="outer", combine_attrs="drop_conflicts",
                               chunks={"point": int(config.get("chunk_size", 250))})
        if ds.sizes["point"] != expected:
            raise io.CorruptDatasetError(
                f"{scene}/{part}: combined {ds.sizes['point']} points, expected {expected}")
        if not np.array_equal(ds["point"].values, np.arange(expected)):
            raise io.CorruptDatasetError(f"{scene}/{part}: the chunks do not cover the grid "
                                         f"once each")
        ds = kind.reduce(scene, s, part, ds)
    for k in ("chunk_index", "part", "history", "title", "data_sha256"):
        ds.attrs.pop(k, None)
    ds.attrs.update(_attrs(f"stickslip scene {scene} ({part})", scene, s,
                           f"reduce {len(paths)} chunks"))
    return ds


# ---------------------------------------------------------------------------
# reading, figures and tables
# ---------------------------------------------------------------------------

def open_scene_dataset(path, scene, settings):
    """Open and load a scene's dataset, refusing it unless its settings hash is current.

    Raises
    ------
    stickslip.model.io.CorruptDatasetError
        If the file cannot be read or lacks its CF metadata.
    StaleDatasetError
        If it was computed from other settings.
    """
    ds = io.open_checked(path)
    try:
        check_settings_hash(ds.attrs, scene, settings, str(path))
        return ds.load()
    finally:
        ds.close()


def plot_figure(config, figure, data_paths, out_stem):
    """Draw one figure of a scene from its NetCDF file(s) only; writes ``out_stem`` with
    each of the config's ``figure_formats`` (PNG and PDF by default) as suffix.

    ``figure`` is a figure id (``scene`` or ``scene + suffix``); ``data_paths``
    the datasets of its parts, in the order of :attr:`FigurePlan.parts`.

    Raises
    ------
    ConfigError
        If the figure is unknown; StaleDatasetError if a dataset is stale.
    """
    from stickslip.paper import plotting

    p = plan(config)
    if figure not in p.figures:
        raise ConfigError(f"no figure {figure!r}; the config draws {', '.join(p.figures)}")
    f = p.figures[figure]
    spec = next(x for x in kind_of(f.settings).figures if x.suffix == f.suffix)
    # each dataset is checked against the settings of the scene that writes it (another
    # scene's, for a dataset the figure draws over)
    owners = [p.datasets[d].scene for d in f.datasets]
    datasets = {part: open_scene_dataset(path, owner, p.config["scenes"][owner])
                for part, owner, path in zip(f.parts, owners, data_paths)}
    fig = spec.plot(datasets, f.settings)
    plotting.save(fig, out_stem, p.config["figure_formats"])


def write_tables(config, scene, data_paths, out_dir, log=None):
    """Write a scene's tables into ``out_dir`` from its datasets (one per part, in order).

    Raises
    ------
    ConfigError
        If the scene has no tables; StaleDatasetError if a dataset is stale.
    """
    p = plan(config)
    if scene not in p.tables:
        raise ConfigError(f"scene {scene}: its kind writes no tables")
    t = p.tables[scene]
    datasets = {part: open_scene_dataset(path, scene, t.settings)
                for part, path in zip(t.parts, data_paths)}
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    kind_of(t.settings).tables(scene, t.settings, datasets, Path(out_dir),
                               log or (lambda msg: None))


def run_scene(config, scene, out, *, threads=None, progress=None):
    """Run one chunked scene in-process through the workflow's own steps; write its dataset.

    Each chunk is computed by :func:`compute_chunk` and written as the workflow
    writes it, then :func:`reduce_chunks` combines them, so the file is the one
    ``snakemake`` would make.  Scenes with several parts (a ``map_comparison``
    with a locus study) write ``out`` for the main part and ``<stem>_<part>.nc``
    for the others.  Everything is validated before any work starts.  ``progress``:
    a bar over the scene's points on stderr (None: only on a terminal; True, False).

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    ConfigError
        If the config is invalid, the scene unknown or not a chunked (sweep) kind.
    """
    import tempfile

    p = plan(config)
    config = p.config
    if scene not in config["scenes"]:
        raise ConfigError(f"--scene {scene}: no such scene; the config has "
                          f"{', '.join(sorted(config['scenes']))}")
    ids = p.scene_datasets(scene)
    if not all(p.datasets[i].chunked for i in ids.values()):
        raise ConfigError(f"--scene {scene}: kind {config['scenes'][scene]['kind']} is not a "
                          f"sweep (use snakemake for it)")
    out = Path(out)
    if out.suffix != ".nc":
        raise ConfigError(f"--out {out}: must end in .nc")
    threads = int(threads or config["threads"])
    total = sum(p.datasets[i].n_points for i in ids.values())
    done = [0]
    meter = progress_bar(total, scene, progress, unit="point")

    def bar(label, k, n, _t0):
        meter.update(done[0] + k - meter.n)

    written = []
    with meter, tempfile.TemporaryDirectory(prefix=".stickslip-", dir=out.parent if
                                            out.parent.exists() else None) as tmp:
        for part, did in ids.items():
            paths = []
            for i, rel in enumerate(p.chunk_files(did)):
                ds = compute_chunk(config, scene, i, part=part, threads=threads, progress=bar)
                done[0] += ds.sizes["point"]
                path = Path(tmp) / rel
                io.write_netcdf(ds, path)
                paths.append(path)
            red = reduce_chunks(config, scene, paths, part=part)
            target = out if part == "main" else out.with_name(f"{out.stem}_{part}.nc")
            io.write_netcdf(red, target)
            written.append(target)
    return written
