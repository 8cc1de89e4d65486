# Helpers shared by the rules: paths, the scene catalogue and chunk lists.
import os
import sys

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
    if s["kind"] == "trade_study":
        return f"{RESULTS}/data/studies/{wildcards.scene}.nc"
    return f"{RESULTS}/data/sweeps/{wildcards.scene}.nc"


def all_targets():
    out = []
    for name in SCENES:
        out += expand(f"{RESULTS}/figures/{name}.{{ext}}", ext=["png", "pdf"])
    for name in scenes_of("trade_study"):
        out.append(f"{RESULTS}/tables/{name}/trade_study.csv")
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


def _quarantine_corrupt_chunks():
    """Verify existing chunk files before the DAG is built; corrupt ones are redone."""
    paths = []
    for name in scenes_of(*pipeline.SWEEP_KINDS):
        for part in pipeline.sweep_parts(SCENES[name]):
            paths += chunk_files(name, part)
    from stickslip.io import quarantine_corrupt

    quarantine_corrupt(paths, log=lambda m: print(m, file=sys.stderr))


_quarantine_corrupt_chunks()


from stickslip.archive import archive_name

ARCHIVE_NAME = archive_name(config)


def scene_data_map():
    """Scene -> the dataset files (relative to the results root) its figure reads."""
    out = {}
    for name, s in SCENES.items():
        wc = type("WC", (), {"scene": name})
        out[name] = [os.path.relpath(data_of(wc), RESULTS)]
    return out


CAPTIONS = {
    "stick_map": "Fig. 5 (Sec. 2.3, eqs. 8-9): left, the duration (in forcing periods) "
    "of a sticking phase with offset lambda that begins at forcing phase 0 (support at "
    "its centre, x_B = 0, as the paper's lambda = C/x_s implies); right, which equation "
    "ends it in the (alpha, lambda) plane; the central diamond "
    "abs(alpha) + abs(lambda) <= 1 sticks for ever, abs(lambda) > 1 cannot stick.",
    "reference_maps": "Fig. 6 (Sec. 3.3): partition of the a-Omega plane; blue where "
    "endless sticking is possible (11), pink where the symmetric sliding cycle exists "
    "(17)-(20), dashed green the locus a Omega^2 = c(eta) of eq. (22).",
    "bifurcation": "Bifurcation diagram (Sec. 3.4): positions x/x_s where sliding "
    "phases end in the recorded periods after the transient; blue where sticking "
    "starts, red where the block keeps sliding; homogeneous initial conditions.",
    "time_history": "Time history (Sec. 4): the last time units of position and "
    "velocity, with the support's motion dashed and sticking phases shaded.",
    "phase_portrait": "Phase portrait (Sec. 4): the whole run from t = 0 and a 3-D "
    "view (t, x, v) of its last time units.",
    "trade_study": "Speed against accuracy: error at the stroboscopic points against "
    "CPU time (log-log), one line per method, for each case.",
    "map_comparison": "Simulated long-term responses on the a-Omega grid for each eta "
    "(pixels) with the analytic boundaries of (11) and (17) and the locus (22).",
}


def caption_of(scene):
    s = SCENES[scene]
    params = ", ".join(
        f"{k} = {s[k]:g}" for k in ("a", "Omega", "eta") if isinstance(s.get(k), float)
    )
    return f"{scene}: {CAPTIONS[s['kind']]}" + (
        f" Parameters: {params}." if params else ""
    )
