"""The integrity safeguards of stickslip.model.io, each exercised by the failure it guards against.

* value checksum: a file whose *values* change while it stays perfectly readable (and keeps
  its old ``data_sha256`` attribute) is refused and quarantined;
* atomic write: a write interrupted part-way by an exception leaves nothing at the final
  name, no temporary file behind, and an earlier complete file untouched.
"""

import netCDF4
import numpy as np
import pytest
import xarray as xr

from stickslip.model import io


def _dataset(offset=0.0):
    return xr.Dataset(
        {"x": ("n", np.linspace(0.0, 1.0, 50) + offset, {"units": "1", "long_name": "position"}),
         "code": ("n", np.arange(50, dtype=np.int32) % 3,
                  {"units": "1", "long_name": "a categorical code"})},
        coords={"n": ("n", np.arange(50), {"units": "1", "long_name": "index"})},
        attrs=io.cf_attrs("integrity test"))


def _tamper_values(path):
    """Change one value in place through netCDF4: the file stays valid, attributes kept."""
    with netCDF4.Dataset(path, "a") as nc:
        nc["x"][7] = nc["x"][7] + 0.25
        assert "data_sha256" in nc.ncattrs()


def test_changed_values_with_the_old_checksum_are_refused(tmp_path):
    path = tmp_path / "chunk.nc"
    io.write_netcdf(_dataset(), path)
    io.verify_file(path)  # a clean file passes
    before = xr.open_dataset(path).attrs["data_sha256"]
    _tamper_values(path)
    with io.open_checked(path) as ds:  # still perfectly readable, same checksum attribute
        assert ds.attrs["data_sha256"] == before
        assert float(ds["x"][7]) == pytest.approx(7 / 49 + 0.25)
    with pytest.raises(io.CorruptDatasetError, match="checksum"):
        io.verify_file(path)
    logged = []
    moved = io.quarantine_corrupt([path, tmp_path / "absent.nc"], log=logged.append)
    assert moved == [str(path)] and not path.exists()
    assert (tmp_path / "chunk.nc.corrupt").exists()
    assert len(logged) == 1 and "chunk.nc" in logged[0]


def test_checksum_covers_integer_variables(tmp_path):
    path = tmp_path / "codes.nc"
    io.write_netcdf(_dataset(), path)
    with netCDF4.Dataset(path, "a") as nc:
        nc["code"][3] = 2 if int(nc["code"][3]) != 2 else 1
    with pytest.raises(io.CorruptDatasetError, match="checksum"):
        io.verify_file(path)


class Injected(RuntimeError):
    pass


def _interrupting_to_netcdf(monkeypatch):
    """Make Dataset.to_netcdf write a truncated file at its target, then fail."""
    real = xr.Dataset.to_netcdf
    targets = []

    def broken(self, path=None, *args, **kwargs):
        real(self, path, *args, **kwargs)
        with open(path, "r+b") as fh:  # leave it half written
            fh.truncate(fh.seek(0, 2) // 2)
        targets.append(path)
        raise Injected("disk full (injected mid-write)")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    return targets


def test_interrupted_write_leaves_no_file_at_the_final_name(tmp_path, monkeypatch):
    targets = _interrupting_to_netcdf(monkeypatch)
    path = tmp_path / "out.nc"
    with pytest.raises(Injected):
        io.write_netcdf(_dataset(), path)
    assert targets, "the write never started"
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []  # the partial temporary file is gone too


def test_interrupted_write_keeps_the_earlier_complete_file(tmp_path, monkeypatch):
    path = tmp_path / "out.nc"
    io.write_netcdf(_dataset(), path)
    good = path.read_bytes()
    _interrupting_to_netcdf(monkeypatch)
    with pytest.raises(Injected):
        io.write_netcdf(_dataset(offset=1.0), path)
    assert path.read_bytes() == good
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.nc"]
    monkeypatch.undo()
    io.verify_file(path)


@pytest.mark.parametrize("dtype", ["<U40", object])
def test_string_variables_verify_after_a_round_trip(tmp_path, dtype):
    """A string variable held wider than its text (or as objects) comes back from the
    file as the narrowest unicode: the checksum must not depend on that."""
    ds = _dataset()
    ds["reason"] = ("m", np.array(["grazing", ""], dtype=dtype),
                    {"long_name": "why the branch ended"})
    path = tmp_path / "strings.nc"
    io.write_netcdf(ds, path)
    io.verify_file(path)
    with netCDF4.Dataset(path, "a") as nc:  # and a changed string is still caught
        nc["reason"][0] = "fold"
    with pytest.raises(io.CorruptDatasetError, match="checksum mismatch"):
        io.verify_file(path)
