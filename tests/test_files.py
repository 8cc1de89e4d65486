"""Files the project writes and reads back: atomic, permissions from the umask, safe archives.

The archive extraction is the project's own (no ``tarfile`` ``filter=``, which Python
3.11 gains only in 3.11.4), so these tests exercise it on every Python.
"""

import io as _io
import os
import stat
import tarfile
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from stickslip.model import io
from stickslip.workflow import archive


def tiny_dataset():
    ds = xr.Dataset({"y": ("x", np.arange(4.0), {"long_name": "y", "units": "1"})},
                    coords={"x": ("x", np.arange(4), {"long_name": "x", "units": "1"})})
    ds.attrs.update(io.cf_attrs("tiny test dataset"))
    return ds


def mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


@pytest.fixture
def umask():
    """Set a umask for the test, restore the caller's afterwards."""
    old = os.umask(0o022)
    yield lambda m: os.umask(m)
    os.umask(old)


@pytest.mark.parametrize("mask,want", [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)])
def test_written_files_follow_the_umask(tmp_path, umask, mask, want):
    umask(mask)
    nc = tmp_path / "d" / "x.nc"
    io.write_netcdf(tiny_dataset(), nc)
    csv = tmp_path / "t" / "table.csv"
    io.write_text_atomic(csv, "a,b\n1,2\n")
    for p in (nc, csv):
        assert mode(p) == want, (p, oct(mode(p)))
    # nothing left behind but the final files
    assert sorted(p.name for p in (tmp_path / "d").iterdir()) == ["x.nc"]
    # (archives: test_pipeline.py::test_archive_of_the_test_config_verifies)


def test_pipeline_tables_use_the_atomic_writer(tmp_path, umask):
    """The comparison CSVs go through the same writer (no stray .tmp, umask modes)."""
    from stickslip.peers import trade_study

    umask(0o022)
    ds = xr.Dataset({"case": ("run", ["c"]), "method": ("run", ["exact"]),
                     "setting": ("run", [1e-13]), "cpu_seconds": ("run", [1.0]),
                     "strobe_error": ("run", [0.0]), "ok": ("run", [1])})
    for c in ("cost", "event_time_error", "slide_end_error", "events_match",
              "label_correct", "compile_seconds"):
        ds[c] = ("run", [0.0])
    out = tmp_path / "ts.csv"
    trade_study.to_csv(ds, out)
    assert mode(out) == 0o644 and out.read_text().startswith("case,method,setting")
    assert [p.name for p in tmp_path.iterdir()] == ["ts.csv"]


def test_a_failed_write_keeps_the_earlier_file(tmp_path):
    p = tmp_path / "x.txt"
    io.write_text_atomic(p, "complete\n")
    with pytest.raises(RuntimeError, match="boom"), io.atomic_write_path(p) as tmp:
        tmp.write_text("half")
        raise RuntimeError("boom")
    assert p.read_text() == "complete\n"
    assert [q.name for q in tmp_path.iterdir()] == ["x.txt"]


# ---------------------------------------------------------------------------
# archive extraction: members checked before anything is written
# ---------------------------------------------------------------------------

def _tar(path, members):
    """Write a .tar.gz from (TarInfo, bytes or None) pairs."""
    with tarfile.open(path, "w:gz") as tar:
        for info, data in members:
            if data is not None:
                info.size = len(data)
                tar.addfile(info, _io.BytesIO(data))
            else:
                tar.addfile(info)
    return path


def _file(name, data=b"x", mode=0o600):
    info = tarfile.TarInfo(name)
    info.mode = mode
    info.uid = info.gid = 4242  # never applied: files belong to the extracting user
    return info, data


def _special(name, kind, target=""):
    info = tarfile.TarInfo(name)
    info.type = kind
    info.linkname = target
    return info, None


def _dir(name):
    info = tarfile.TarInfo(name)
    info.type = tarfile.DIRTYPE
    info.mode = 0o700
    return info, None


UNSAFE = {
    "absolute path": ([_file("/tmp/stickslip-escape-abs")], "unsafe path"),
    "parent folder": ([_dir("top"), _file("top/../../escape")], "unsafe path"),
    "symlink out of the tree": ([_dir("top"), _special("top/l", tarfile.SYMTYPE, "/etc")],
                                "symbolic link"),
    "symlink inside the tree": ([_dir("top"), _file("top/a"),
                                 _special("top/l", tarfile.SYMTYPE, "a")], "symbolic link"),
    "hard link": ([_dir("top"), _special("top/h", tarfile.LNKTYPE, "/etc/passwd")],
                  "hard link"),
    "device": ([_dir("top"), _special("top/dev", tarfile.CHRTYPE)], "device"),
    "fifo": ([_dir("top"), _special("top/fifo", tarfile.FIFOTYPE)], "FIFO"),
    "duplicate member": ([_dir("top"), _file("top/a"), _file("top/a")], "twice"),
}


@pytest.mark.parametrize("case", sorted(UNSAFE))
def test_unsafe_archive_members_are_refused(tmp_path, case):
    members, why = UNSAFE[case]
    arc = _tar(tmp_path / "bad.tar.gz", members)
    dest = tmp_path / "dest"
    dest.mkdir()
    with pytest.raises(io.CorruptDatasetError, match=why):
        archive._extract(arc, dest)
    problems = archive.verify_archive(arc)
    assert len(problems) == 1 and why in problems[0]
    assert not Path("/tmp/stickslip-escape-abs").exists()
    assert not (tmp_path / "escape").exists()
    if case != "duplicate member":  # checked before anything is written
        assert list(dest.iterdir()) == []


def test_sound_archive_extracts_with_umask_modes(tmp_path, umask):
    umask(0o022)
    arc = _tar(tmp_path / "ok.tar.gz", [_dir("top"), _dir("top/data"),
                                        _file("top/data/a.txt", b"hello", mode=0o777),
                                        _file("./top/b.txt", b"world", mode=0o600)])
    dest = tmp_path / "dest"
    dest.mkdir()
    root = archive._extract(arc, dest)
    assert root == (dest / "top").resolve()
    assert (root / "data/a.txt").read_bytes() == b"hello"
    assert (root / "b.txt").read_bytes() == b"world"
    assert mode(root / "data/a.txt") == 0o644 and mode(root / "b.txt") == 0o644
    assert os.stat(root / "b.txt").st_uid == os.getuid()
