# Helpers shared by the rules: paths, the scene catalogue and chunk lists.
import os

from stickslip import pipeline

pipeline.check_config(config)

RESULTS = config.get("results", "results")
SCENES = config["scenes"]

# Concurrency hygiene: one numba cache for every job (warmed once before the
# fan-out, see warmup.smk), and no HDF5 file locks, which fail on NFS/Lustre.
os.environ.setdefault(
    "NUMBA_CACHE_DIR", os.path.abspath(config.get("numba_cache_dir", ".numba_cache"))
)
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")


wildcard_constraints:
    scene="|".join(SCENES) if SCENES else "none",
    part="main|locus",
    idx=r"\d+",


def scenes_of(*kinds):
    return [name for name, s in SCENES.items() if s["kind"] in kinds]


def chunk_files(scene, part):
    n = pipeline.n_chunks(config, scene, part)
    return [f"{RESULTS}/data/chunks/{scene}/{part}_{i:04d}.nc" for i in range(n)]


def data_of(wildcards):
    """The NetCDF file a scene's figure is drawn from."""
    s = SCENES[wildcards.scene]
    if s["kind"] in ("stick_map", "reference_maps"):
        return f"{RESULTS}/data/analytic/{wildcards.scene}.nc"
    if s["kind"] in ("time_history", "phase_portrait"):
        return f"{RESULTS}/data/histories/{pipeline.history_case(s)}.nc"
    return f"{RESULTS}/data/sweeps/{wildcards.scene}.nc"


def all_targets():
    out = []
    for name in SCENES:
        if SCENES[name]["kind"] != "trade_study":
            out += expand(f"{RESULTS}/figures/{name}.{{ext}}", ext=["png", "pdf"])
    for name in scenes_of("map_comparison"):
        out += [
            f"{RESULTS}/tables/{name}/map_comparison_confusion.csv",
            f"{RESULTS}/tables/{name}/comparison.nc",
            f"{RESULTS}/figures/{name}_locus_fit.png",
        ]
    return out


def locus_figures():
    return [
        f"{RESULTS}/figures/{name}_locus_fit.{ext}"
        for name in scenes_of("map_comparison")
        for ext in ("png", "pdf")
    ]


def locus_input(wc):
    if "locus" in pipeline.sweep_parts(SCENES[wc.scene]):
        return [f"{RESULTS}/data/sweeps/{wc.scene}_locus.nc"]
    return []
