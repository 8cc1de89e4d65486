"""Archives that can be trusted: datasets, config, environment, figures and SHA-256 sums.

Layout of ``stickslip-<version>-<confighash>.tar.gz``::

    stickslip-<version>-<hash>/
        MANIFEST.sha256      sha256 and path of every other file
        manifest.json        version, config hash, scene -> dataset file
        config.yaml          the resolved configuration
        environment.yml      the conda environment of the project
        pip-freeze.txt       the Python packages of the run
        data/...             final datasets (sweeps, analytic maps, histories)
        tables/...           comparison tables
        figures/...          PNG and PDF figures
"""

from __future__ import annotations

import hashlib
import io as _io
import json
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path, PurePosixPath

from ._extras import require

(yaml,) = require("workflow", "yaml", what="stickslip.archive")

from . import __version__  # noqa: E402
from .io import CorruptDatasetError, atomic_write_path, config_hash, open_checked  # noqa: E402

__all__ = ["archive_name", "make_archive", "verify_archive", "figures_from_archive",
           "REQUIRED_VARIABLES"]

#: Variables each kind of scene dataset must carry (the archive schema).
REQUIRED_VARIABLES = {
    "stick_map": {"region"},
    "reference_maps": {"sticking_possible", "sliding_possible", "region", "g", "locus_a"},
    "bifurcation": {"x_tilde", "sticks", "n_slide_ends", "status"},
    "time_history": {"x", "v", "sticking", "x_base", "v_base"},
    "phase_portrait": {"x", "v", "sticking"},
    "map_comparison": {"response", "period", "lyapunov", "sticking_possible",
                       "sliding_possible", "region", "converged"},
}


def archive_name(config) -> str:
    return f"stickslip-{__version__}-{config_hash(config)}"


def _sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _pip_freeze():
    try:
        out = subprocess.run([sys.executable, "-m", "pip", "freeze"], capture_output=True,
                             text=True, timeout=120)
        return out.stdout
    except (OSError, subprocess.SubprocessError) as exc:
        return f"# pip freeze failed: {exc}\n"


def make_archive(config, scene_data, results_dir, out_path, *, environment_file=None):
    """Bundle a run into one ``.tar.gz`` (written atomically).

    Parameters
    ----------
    config : dict
        The resolved configuration.
    scene_data : dict
        Scene name -> list of its dataset paths (relative to ``results_dir``).
    results_dir : path
        Root of the results (``data/``, ``tables/``, ``figures/`` below it).
    out_path : path
        The archive to write.
    """
    results_dir = Path(results_dir)
    out_path = Path(out_path)
    top = out_path.name.removesuffix(".tar.gz")
    files = {}
    for sub in ("data/sweeps", "data/analytic", "data/histories", "tables", "figures"):
        base = results_dir / sub
        if base.exists():
            for p in sorted(base.rglob("*")):
                if p.is_file() and not p.name.endswith((".tmp", ".corrupt")):
                    files[str(p.relative_to(results_dir))] = p
    blobs = {
        "config.yaml": yaml.safe_dump(config, sort_keys=True).encode(),
        "pip-freeze.txt": _pip_freeze().encode(),
        "manifest.json": json.dumps({
            "version": __version__, "config_hash": config_hash(config),
            "scenes": {k: {"kind": config["scenes"][k]["kind"], "data": v}
                       for k, v in scene_data.items()}}, indent=2, sort_keys=True).encode(),
    }
    if environment_file and Path(environment_file).exists():
        blobs["environment.yml"] = Path(environment_file).read_bytes()
    lines = [f"{hashlib.sha256(b).hexdigest()}  {name}" for name, b in sorted(blobs.items())]
    lines += [f"{_sha256(p)}  {name}" for name, p in sorted(files.items())]
    blobs["MANIFEST.sha256"] = ("\n".join(lines) + "\n").encode()
    with atomic_write_path(out_path) as tmp, tarfile.open(tmp, "w:gz") as tar:
        for name, b in sorted(blobs.items()):
            info = tarfile.TarInfo(f"{top}/{name}")
            info.size = len(b)
            info.mtime = 0
            tar.addfile(info, _io.BytesIO(b))
        for name, p in sorted(files.items()):
            tar.add(p, arcname=f"{top}/{name}", recursive=False)
    return out_path


def _member_parts(member):
    """Path components of a tar member, refusing anything that could leave the folder."""
    name = member.name
    parts = PurePosixPath(name.replace("\\", "/")).parts
    if name.startswith(("/", "\\")) or ".." in parts:
        raise CorruptDatasetError(f"unsafe path in archive: {name!r}")
    if not (member.isreg() or member.isdir()):
        kind = ("symbolic link" if member.issym() else "hard link" if member.islnk()
                else "device or FIFO")
        raise CorruptDatasetError(f"archive member {name!r} is a {kind}; only regular files "
                                  f"and folders are allowed")
    return tuple(p for p in parts if p != ".")


def _extract(archive, dest):
    # Our own checked extraction instead of ``extractall(filter="data")``, which
    # Python 3.11 gains only in 3.11.4: every member is checked before anything
    # is written (no absolute paths, no "..", no links, only files and folders),
    # and files are written with the umask's permissions, never the archive's
    # owner or mode bits.
    dest = Path(dest).resolve()
    with tarfile.open(archive, "r:gz") as tar:
        members = [(m, _member_parts(m)) for m in tar.getmembers()]
        for m, parts in members:
            if not parts:
                continue
            target = dest.joinpath(*parts)
            if not target.resolve().is_relative_to(dest):
                raise CorruptDatasetError(f"unsafe path in archive: {m.name!r}")
            if m.isdir():
                target.mkdir(parents=True, exist_ok=True)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            try:
                with tar.extractfile(m) as src, open(target, "xb") as out:
                    shutil.copyfileobj(src, out)
            except FileExistsError:
                raise CorruptDatasetError(f"archive member {m.name!r} appears twice") from None
    tops = [p for p in Path(dest).iterdir() if p.is_dir()]
    if len(tops) != 1:
        raise CorruptDatasetError("archive must contain exactly one top-level folder")
    return tops[0]


def verify_archive(archive):
    """Check an archive; returns a list of human-readable problems (empty when sound)."""
    problems = []
    archive = Path(archive)
    if not archive.exists():
        return [f"{archive}: no such file"]
    with tempfile.TemporaryDirectory() as tmp:
        try:
            root = _extract(archive, tmp)
        except (tarfile.TarError, OSError, EOFError, CorruptDatasetError) as exc:
            return [f"{archive}: not a readable .tar.gz archive ({exc})"]
        man = root / "MANIFEST.sha256"
        if not man.exists():
            return ["MANIFEST.sha256 is missing"]
        listed = {}
        for line in man.read_text().splitlines():
            if line.strip():
                digest, name = line.split("  ", 1)
                listed[name] = digest
        present = {str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()}
        present.discard("MANIFEST.sha256")
        for name in sorted(present - set(listed)):
            problems.append(f"{name}: in the archive but not in MANIFEST.sha256")
        for name, digest in sorted(listed.items()):
            p = root / name
            if not p.exists():
                problems.append(f"{name}: listed in MANIFEST.sha256 but missing")
            elif _sha256(p) != digest:
                problems.append(f"{name}: SHA-256 mismatch (modified or corrupted)")
        try:
            manifest = json.loads((root / "manifest.json").read_text())
        except (OSError, ValueError) as exc:
            problems.append(f"manifest.json unreadable ({exc})")
            return problems
        for scene, info in sorted(manifest.get("scenes", {}).items()):
            need = REQUIRED_VARIABLES.get(info["kind"], set())
            for rel in info["data"]:
                p = root / rel
                if not p.exists():
                    problems.append(f"scene {scene}: dataset {rel} missing")
                    continue
                try:
                    with open_checked(p) as ds:
                        missing = need - set(ds.variables)
                        if missing:
                            problems.append(f"scene {scene}: {rel} lacks variables "
                                            f"{sorted(missing)}")
                except CorruptDatasetError as exc:
                    problems.append(f"scene {scene}: {exc}")
    return problems


def figures_from_archive(archive, out_dir):
    """Redraw every figure from the archive's datasets alone (no solver runs)."""
    from .pipeline import plot_scene

    problems = verify_archive(archive)
    if problems:
        raise CorruptDatasetError("archive failed verification:\n  " + "\n  ".join(problems))
    out_dir = Path(out_dir)
    made = []
    with tempfile.TemporaryDirectory() as tmp:
        root = _extract(archive, tmp)
        config = yaml.safe_load((root / "config.yaml").read_text())
        manifest = json.loads((root / "manifest.json").read_text())
        for scene, info in sorted(manifest["scenes"].items()):
            stem = out_dir / scene
            plot_scene(config, scene, [str(root / info["data"][0])], stem)
            made.append(stem.with_suffix(".png"))
    return made
