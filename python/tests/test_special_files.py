"""Files and sizes on the package's surfaces: a FIFO, a device or a directory
given as a record, a power table or an FMU is refused at once, before it is
opened (a FIFO once blocked `awe.Params(power_table=...)` in `open()` past
every signal); a netCDF record is checked from its declared sizes before a
value is read, and a file that is no netCDF, or a truncated one, is told
what it is; a table given as arrays is checked from its shapes before a
value is converted; a file that is no table or record has a word of it
quoted, never a line; `power_table=""` is the paper's model."""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import xarray as xr

import awe

# A check that opened a FIFO would block for ever: these run in a child with
# a generous bound (a loaded machine starts Python and imports numpy in a few
# seconds), so that a regression fails instead of hanging the suite.
CHILD_TIMEOUT_S = 60

needs_fifo = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")


def in_child(code: str, *args: str) -> list:
    """Runs `code` in a fresh interpreter; its last stdout line, as JSON."""
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code), *args], capture_output=True, text=True,
                          timeout=CHILD_TIMEOUT_S)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


@needs_fifo
def test_records_tables_and_fmus_that_are_not_regular_files_are_refused_at_once(tmp_path):
    os.mkfifo(tmp_path / "wind.fifo")
    os.mkfifo(tmp_path / "wind.nc")  # a FIFO named as netCDF is not sniffed either
    (tmp_path / "folder").mkdir()
    paths = [str(tmp_path / "wind.fifo"), str(tmp_path / "wind.nc"), "/dev/zero", str(tmp_path / "folder")]
    kinds = ["a FIFO", "a FIFO", "a device", "a directory"]
    got = in_child(
        """
        import json, sys
        import awe
        out = []
        for path in json.loads(sys.argv[1]):
            row = []
            for call in (lambda: awe.read_record(path), lambda: awe.Params(power_table=path),
                         lambda: awe.fmu.simulate_fmu(path)):
                try:
                    call()
                    row.append("accepted")
                except (awe.RecordError, ValueError) as e:
                    row.append(str(e))
            out.append(row)
        print(json.dumps(out))
        """,
        json.dumps(paths),
    )
    for path, kind, (record, table, fmu) in zip(paths, kinds, got):
        assert record.startswith(f"{path}: {kind}, not a regular file"), record
        assert table.startswith(f"power table {path}: {kind}, not a regular file"), table
        assert fmu == f"FMU {path}: {kind}, not a regular file", fmu


def test_a_file_that_is_no_table_or_record_has_a_word_quoted_never_a_line(tmp_path):
    passwd = tmp_path / "passwd"
    passwd.write_text("root:x:0:0:root:/root:/bin/bash\nbin:x:1:1::/:\n")
    with pytest.raises(ValueError) as e:
        awe.Params(power_table=passwd)
    assert str(e.value) == (
        f"{passwd}:1:1: bad power table header field `root\u2026`: expected `v_m_s` as the first column "
        "(the wind speed in m/s)"
    )
    with pytest.raises(awe.RecordError) as e:
        awe.read_record(passwd)
    assert str(e.value).startswith(f"{passwd}:1:1: unknown record format at `root\u2026`: "), str(e.value)
    assert "x:0" not in str(e.value)


def test_an_empty_power_table_is_the_papers_model():
    paper, empty = awe.Params(), awe.Params(power_table="")
    assert empty.power() == {"model": "paper"} == paper.power()
    assert empty.to_dict() == paper.to_dict()
    rec = awe.read_record()
    rec = awe.Record.from_arrays(rec.times[:96], rec.gates_m, rec.speeds[:96])
    got = awe.run(rec, sensor="single", objective="ee", params=awe.Params(power_table=""), bootstrap=0)
    want = awe.run(rec, sensor="single", objective="ee", bootstrap=0)
    assert got["metrics"] == want["metrics"]


class Unconvertible:
    """An array-like of `n` items whose values must not be converted (the
    table's size is to be checked from its length first)."""

    ndim = 1

    def __init__(self, n, ndim=1, rows=()):
        self.n, self.ndim, self.rows = n, ndim, rows

    def __len__(self):
        return self.n

    def __iter__(self):
        if self.ndim == 2:
            return iter(self.rows)
        raise AssertionError("the values were converted before the size was checked")

    def tolist(self):
        raise AssertionError("the values were converted before the size was checked")


class Frame:
    """A DataFrame of 1e8 rows in the table file's layout whose indexing or
    conversion (seconds and gigabytes for a real one) must not start."""

    def __init__(self, rows, columns):
        self.shape = (rows, len(columns))
        self.columns = columns
        self.index = Unconvertible(rows)

    def set_index(self, _column):
        raise AssertionError("the frame was indexed before its shape was checked")

    def to_numpy(self):
        raise AssertionError("the frame was converted before its shape was checked")


def test_table_shapes_are_checked_before_any_value_is_converted():
    huge = 10**8
    cases = [
        ((Unconvertible(huge), [100.0], Unconvertible(huge)), "power_table (arrays):258:1: more than 256 speeds (rows)"),
        (([0.0, 1.0], Unconvertible(huge), [[1.0], [2.0]]), "power_table (arrays):1:66: more than 64 heights"),
        # A row of 1e8 values in a 2-D array: its own length, not a conversion of every row.
        (([0.0, 1.0], [100.0], Unconvertible(2, ndim=2, rows=[Unconvertible(huge), Unconvertible(huge)])),
         f"power_table (arrays):2:3: expected 2 fields (a speed and one value per height), found {huge + 1}"),
        (Frame(huge, ["v_m_s", "100"]), "power_table (DataFrame):258:1: more than 256 speeds (rows)"),
        (Frame(10, ["v_m_s"] + [str(100 + h) for h in range(65)]), "power_table (DataFrame):1:66: more than 64 heights"),
    ]
    for table, words in cases:
        with pytest.raises(ValueError) as e:
            awe.Params(power_table=table)
        assert str(e.value).startswith(words), str(e.value)
    # A zero-stride view of 256 x 1e9 values: refused from the first row's length.
    wide = np.broadcast_to(1.0, (256, 10**9))
    with pytest.raises(ValueError, match="found 1000000001"):
        awe.Params(power_table=(np.arange(256.0), [100.0], wide))


def big_netcdf4(path, intervals):
    """A small netCDF-4 file that declares `intervals` x 4 speeds: chunked
    variables never written take no space."""
    h5netcdf = pytest.importorskip("h5netcdf")
    with h5netcdf.File(path, "w") as f:
        f.dimensions = {"time": intervals, "height": 4}
        t = f.create_variable("time", ("time",), "f8", chunks=(1 << 16,))
        t.attrs["units"] = "seconds since 1970-01-01"
        h = f.create_variable("height", ("height",), "f8")
        h[:] = [150.0, 200.0, 250.0, 300.0]
        h.attrs["units"] = "m"
        for name in ("u", "v"):
            f.create_variable(name, ("time", "height"), "f4", chunks=(1 << 14, 4)).attrs["units"] = "m s-1"
    return path


def test_a_netcdf_record_is_checked_from_its_declared_sizes(tmp_path):
    """Once 62 s and 4.9 GB, then a raw MemoryError: the 2e8 declared times
    were decoded and indexed, the components read, before any check."""
    path = big_netcdf4(tmp_path / "big.nc", 2 * 10**8)
    assert path.stat().st_size < 100_000
    with pytest.raises(awe.RecordError) as e:
        awe.read_record(path)
    assert str(e.value) == f"{path}: intervals: 200000000 exceeds the limit of 1000000 (MAX_INTERVALS)"
    assert e.value.path == str(path)
    # The same dataset opened by the user: the components' speed is not
    # computed (read) before the sizes are checked.
    with xr.open_dataset(path, engine="h5netcdf", decode_times=False, create_default_indexes=False) as ds:
        with pytest.raises(awe.RecordError, match="MAX_INTERVALS"):
            awe.Record.from_xarray(ds)
    # Within the limits, the same layout reads (the times decoded after the check).
    small = tmp_path / "small.nc"
    season = awe.read_record()
    speeds = np.asarray(season.speeds)[:48, :4]
    ds = xr.Dataset(
        {"u": (("time", "height"), speeds * 0.6), "v": (("time", "height"), speeds * 0.8)},
        coords={"time": np.asarray(season.times[:48]).astype("datetime64[s]"), "height": np.asarray(season.gates_m[:4])},
    )
    ds["u"].attrs["units"] = ds["v"].attrs["units"] = "m s-1"
    ds.to_netcdf(small, engine="h5netcdf")
    rec = awe.read_record(small)
    assert list(rec.times) == list(season.times[:48])
    np.testing.assert_allclose(rec.speeds, speeds, rtol=1e-15)  # hypot(0.6 s, 0.8 s) = s, to rounding


def test_a_file_that_is_no_netcdf_or_a_truncated_one_is_told_what_it_is(tmp_path):
    season = awe.read_record().to_xarray().isel(time=slice(0, 96))
    nc3, nc4 = tmp_path / "r3.nc", tmp_path / "r4.nc"
    season.to_netcdf(nc3, engine="scipy")
    season.to_netcdf(nc4, engine="h5netcdf")
    whole3, whole4 = nc3.read_bytes(), nc4.read_bytes()
    cases = {
        "header3.nc": (whole3[:100], "a truncated netCDF-3 file (it ends inside its header)"),
        "data3.nc": (whole3[:-10], f"a truncated netCDF-3 file (its header declares {len(whole3)} bytes, "
                                   f"the file has {len(whole3) - 10})"),
        "half4.nc": (whole4[: len(whole4) // 2], "a truncated netCDF-4 file ("),
        "csv.nc": (b"time,150,200\n0,1,2\n1800,2,3\n", "not a netCDF file: it is text (a text record? name it .csv"),
        "binary.nc": (bytes(range(256)) * 4, "not a netCDF file: its first bytes are neither netCDF-3's `CDF` "
                                             "signature nor netCDF-4's HDF5 one"),
    }
    for name, (data, words) in cases.items():
        path = tmp_path / name
        path.write_bytes(data)
        with pytest.raises(awe.RecordError) as e:
            awe.read_record(path)
        message = str(e.value)
        assert message.startswith(f"{path}: cannot be read as netCDF: {words}"), message
        assert "engine" not in message and "[netcdf]" not in message, message
    # The whole files read, and alike.
    assert awe.read_record(nc3).speeds.tolist() == awe.read_record(nc4).speeds.tolist()
