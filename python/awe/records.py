"""Wind records from and to the data structures of Python users: array-likes
(:meth:`Record.from_arrays`), pandas frames (:meth:`Record.from_pandas`,
:meth:`Record.to_pandas`), xarray objects and netCDF files
(:meth:`Record.from_xarray`, :meth:`Record.to_xarray`, :func:`read_record`
of a ``.nc`` file). Every path ends in the extension's ``from_arrays``, so a
record from any of them is checked as a read file is, and bad input is named
in the user's terms (the argument, the column, the variable, the dimension)
rather than with a numpy or Rust traceback."""

from __future__ import annotations

import hashlib
import math
import os
import stat
from typing import Any, Callable, Optional, Sequence, Tuple

import numpy as np

from . import _awe
from ._awe import Record, RecordError
from .files import MAX_RECORD_BYTES, NotRegularFile, check_regular

__all__ = ["read_record", "SPEED_NAMES", "HEIGHT_NAMES", "COMPONENT_NAMES", "NETCDF_SUFFIXES"]

#: Names of a wind speed variable that :meth:`Record.from_xarray` recognises, in order.
SPEED_NAMES = ("wind_speed", "wspd", "ws")
#: Names of the height dimension (or coordinate) it recognises, in order.
HEIGHT_NAMES = ("height", "alt", "range", "z")
#: Eastward / northward wind components combined into the speed when no speed variable is there.
COMPONENT_NAMES = (("u", "v"), ("u_wind", "v_wind"), ("eastward_wind", "northward_wind"))
#: CF standard names of a wind speed and of the two components.
_SPEED_STANDARD = "wind_speed"
_COMPONENT_STANDARD = ("eastward_wind", "northward_wind")
#: File name endings read as netCDF by :func:`read_record`.
NETCDF_SUFFIXES = (".nc", ".nc4", ".netcdf", ".cdf")
#: The first bytes of netCDF-3 (classic, 64-bit offset, 64-bit data) and of netCDF-4 (HDF5) files.
_NETCDF_MAGIC = (b"CDF\x01", b"CDF\x02", b"CDF\x05", b"\x89HDF\r\n\x1a\n")
#: Spellings of m/s in a ``units`` attribute (CF's, udunits', the usual ones).
_METRES_PER_SECOND = {"m s-1", "m/s", "m s**-1", "m.s-1", "m s^-1", "meter/second", "meters/second", "metre/second", "metres/second", "ms-1", "mps"}
#: Spellings of metres.
_METRES = {"m", "meter", "meters", "metre", "metres"}

#: The extension's own constructor (times in float64 seconds, then the
#: source and SHA-256 it reports), before the wrapper below takes its name.
_from_float64_arrays: Callable[..., Record] = getattr(Record, "from_arrays")


def _datetimes(times: Any) -> Any:
    """A pandas ``DatetimeIndex`` or Series of datetimes as naive UTC
    ``datetime64`` (tz-aware converted to UTC, naive taken as UTC); anything
    else as given."""
    import pandas

    if isinstance(times, (pandas.DatetimeIndex, pandas.Series)):
        if isinstance(times.dtype, pandas.DatetimeTZDtype) or times.dtype.kind == "M":
            index = pandas.DatetimeIndex(times)
            if index.tz is not None:
                index = index.tz_convert("UTC").tz_localize(None)
            return index.to_numpy()
    return times


def _seconds(name: str, a: Any) -> Any:
    """Interval start times as float64 seconds since 1970-01-01 UTC, from
    numbers (seconds) or ``datetime64`` values. NaT becomes NaN, which the
    record's checks refuse naming the row."""
    if a.dtype.kind == "M":
        return (a - np.datetime64(0, "s")) / np.timedelta64(1, "s")
    return _floats(name, a)


def _array(name: str, values: Any, ndim: int) -> Any:
    """`values` as a numpy array of `ndim` dimensions, or a TypeError naming the argument."""
    try:
        a = np.asarray(values)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: cannot be read as an array ({e})") from None
    if a.ndim != ndim:
        raise ValueError(f"{name} has {a.ndim} dimension(s) (shape {a.shape}); expected {ndim}")
    return a


def _floats(name: str, a: Any) -> Any:
    """A numeric (not bool) array as float64, or a TypeError naming the argument."""
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name}: expected numbers, got an array of {a.dtype}")
    return np.asarray(a, dtype=np.float64)  # no copy of a float64 array, whatever its strides


def _record(
    times: Any,
    gates_m: Any,
    speeds: Any,
    fill: bool,
    source: str,
    names: Tuple[str, str, str] = ("times", "gates_m", "speeds"),
    sha256: Optional[str] = None,
) -> Record:
    """The record of array-likes, the arguments named `names` in messages;
    `sha256` (a file's) replaces the hash of the values."""
    t = _array(names[0], _datetimes(times), 1)
    h = _array(names[1], gates_m, 1)
    # The sizes from the shapes, before any conversion copies a value.
    _awe._check_array_size(len(t), len(h))
    s = _floats(names[2], _array(names[2], speeds, 2))
    return _from_float64_arrays(_seconds(names[0], t), _floats(names[1], h), s, fill, source, sha256)


def from_arrays(times: Any, gates_m: Any, speeds: Any, fill: bool = False) -> Record:
    """Builds a record from array-likes, checked as a read file is.

    Parameters
    ----------
    times : array-like
        Interval start times: seconds (since 1970-01-01 UTC or any origin;
        ints, floats, float32), ``datetime64`` values or a pandas
        ``DatetimeIndex`` (tz-aware times are converted to UTC; naive ones
        are taken as UTC).
    gates_m : array-like
        Gate heights above ground (m), strictly increasing.
    speeds : array-like
        Speeds (m/s), shape ``(len(times), len(gates_m))``; NaN = missing.
    fill : bool
        Fill missing values as ``read_record(fill=True)`` does.

    Raises
    ------
    RecordError
        Naming the array and the index (``arrays: times[2] = 3000: ...``), or
        the size limit, checked from the shapes before anything is copied.
    TypeError, ValueError
        For an argument that is not numbers, or of the wrong shape.
    """
    return _record(times, gates_m, speeds, fill, "arrays")


def from_pandas(frame: Any, fill: bool = False) -> Record:
    """Builds a record from a pandas DataFrame: one row per interval, one
    column per gate height (m, numbers or numeric strings); the times are the
    index (a ``DatetimeIndex`` or seconds) or a ``time`` column.

    Raises
    ------
    RecordError, TypeError, ValueError
        As :meth:`Record.from_arrays`; a column that is not a height is named.
    """
    if "time" in frame.columns:
        times, frame = frame["time"], frame.drop(columns="time")
    else:
        times = frame.index
    heights = []
    for c in frame.columns:
        try:
            heights.append(float(c))
        except (TypeError, ValueError):
            raise ValueError(f"column {c!r}: expected a gate height in m (or `time`)") from None
    return _record(times, heights, frame.to_numpy(), fill, "arrays")


def to_pandas(self: Record) -> Any:
    """The record as a pandas DataFrame: one row per interval, one column per gate height (m).

    Returns
    -------
    pandas.DataFrame
        Indexed by the interval start times, a UTC ``DatetimeIndex`` named
        ``time`` (a record in plain seconds counts from 1970-01-01); NaN
        marks a missing value. ``Record.from_pandas`` reads it back.
    """
    import pandas

    index = pandas.DatetimeIndex(pandas.to_datetime(self.times, unit="s", utc=True), name="time")
    return pandas.DataFrame(self.speeds, index=index, columns=list(self.gates_m))


# ------------------------------------------------------------------ xarray


def _names(obj: Any) -> str:
    return ", ".join(f"`{n}`" for n in obj) or "none"


def _pick(where: str, given: Optional[str], candidates: Sequence[str], present: Sequence[str], argument: str) -> Optional[str]:
    """The name `given` (which must be present) or the first candidate present; None if none is."""
    if given is not None:
        if given not in present:
            raise ValueError(f"{argument}={given!r}: no {where} of that name (there are: {_names(present)})")
        return given
    return next((c for c in candidates if c in present), None)


def _unit_check(what: str, name: str, var: Any, accepted: set, expected: str) -> None:
    units = var.attrs.get("units")
    if units is not None and str(units).strip().lower() not in accepted:
        raise ValueError(f"{what} `{name}` has units {units!r}; expected {expected} (convert it first)")


def _speed_of(ds: Any, speed: Optional[str]) -> Tuple[Tuple[Any, ...], str]:
    """The wind speed of a Dataset and the name it goes by: its DataArray, or
    the two components whose ``hypot`` it is (computed once the sizes are
    checked: on lazily opened variables it reads them)."""
    variables = list(ds.data_vars)
    name = _pick("variable", speed, SPEED_NAMES, variables, "speed")
    if name is None:
        name = next((v for v in variables if ds[v].attrs.get("standard_name") == _SPEED_STANDARD), None)
    if name is not None:
        _unit_check("speed variable", name, ds[name], _METRES_PER_SECOND, "m/s")
        return (ds[name],), name
    pairs = list(COMPONENT_NAMES)
    by_standard = [next((v for v in variables if ds[v].attrs.get("standard_name") == s), None) for s in _COMPONENT_STANDARD]
    east, north = by_standard
    if east is not None and north is not None:
        pairs.append((east, north))
    for u, v in pairs:
        if u in variables and v in variables:
            for n in (u, v):
                _unit_check("wind component", n, ds[n], _METRES_PER_SECOND, "m/s")
            if ds[u].dims != ds[v].dims:
                raise ValueError(f"wind components `{u}` {ds[u].dims} and `{v}` {ds[v].dims} have different dimensions")
            return (ds[u], ds[v]), f"hypot({u}, {v})"
    raise ValueError(
        f"no wind speed variable: expected one of {_names(SPEED_NAMES)} (or standard_name wind_speed), or "
        f"eastward/northward components ({', '.join(f'`{u}`/`{v}`' for u, v in COMPONENT_NAMES)}); "
        f"the dataset has {_names(variables)}: name it with speed="
    )


def _dim(da: Any, given: Optional[str], candidates: Sequence[str], what: str, argument: str, label: str) -> str:
    dims = list(da.dims)
    name = _pick(f"dimension of {label}", given, candidates, dims, argument)
    if name is None:
        # A coordinate of a recognised name along an unnamed dimension (height(range), say).
        for c in candidates:
            if c in da.coords and da[c].ndim == 1 and da[c].dims[0] in dims:
                return da[c].dims[0]
        raise ValueError(
            f"{label} has dimensions {_names(dims)}, none a {what} dimension ({_names(candidates)}): name it with {argument}="
        )
    return name


def _coordinate(da: Any, dim: str, candidates: Sequence[str]) -> Any:
    """The values along dimension `dim`: the first candidate that is a 1-d
    coordinate on it (so a lidar's ``height(range)`` wins over its slant
    ``range``), else the dimension's own coordinate."""
    for c in candidates:
        if c in da.coords and da[c].dims == (dim,):
            return da[c]
    if dim in da.coords:
        return da[dim]
    raise ValueError(f"dimension `{dim}` has no coordinate values: assign them (obj.assign_coords({dim}=...))")


def from_xarray(
    obj: Any,
    speed: Optional[str] = None,
    height: Optional[str] = None,
    time: Optional[str] = None,
    height_offset: float = 0.0,
    fill: bool = False,
) -> Record:
    """Builds a record from an xarray Dataset or DataArray (profiler, lidar,
    reanalysis data), checked as a read file is.

    Parameters
    ----------
    obj : xarray.Dataset or xarray.DataArray
        The data. A DataArray is the speed itself; in a Dataset the speed is
        the variable `speed`, else the first of ``wind_speed``, ``wspd``,
        ``ws`` (or one with ``standard_name = "wind_speed"``), else the
        speed of eastward/northward components ``u``/``v``,
        ``u_wind``/``v_wind`` or ``eastward_wind``/``northward_wind``.
    speed : str, optional
        The speed variable's name.
    height : str, optional
        The height dimension's name (default: the first of ``height``,
        ``alt``, ``range``, ``z``); the first of those names that is a
        coordinate along it (a lidar's ``height(range)``), else its own
        coordinate, gives the gate heights in m, increasing or decreasing.
    time : str, optional
        The time dimension's name (default ``time``): ``datetime64`` values
        (naive ones taken as UTC) or seconds.
    height_offset : float
        Subtracted from the heights to give heights above ground (m): the
        ground's height in the data's datum, e.g. the site's altitude for
        heights above sea level.
    fill : bool
        Fill missing values (NaN, netCDF fill values) as ``read_record(fill=True)`` does.

    Raises
    ------
    ValueError
        Naming the variable, the dimension or the units that do not fit.
    RecordError
        For values that a record refuses, naming the variable, the
        coordinate and the index (``ws[3, 0] = -1: ...``).
    """
    return _from_xarray(obj, speed, height, time, height_offset, fill, None, None)


def _renamed(e: RecordError, source: str, names: Sequence[Tuple[str, str]], height_note: str = "") -> RecordError:
    """`e` with the extension's array names (``times[2]``) replaced by the
    data's own (``time coordinate `time`[2]``), its location kept;
    `height_note` ends a message about the heights (``gates_m``)."""
    text = str(e)
    head = f"{source}: "
    if text.startswith(head):
        body = text[len(head) :]
        if body.startswith("gates_m["):
            body += height_note
        for old, new in names:
            body = body.replace(f"{old}[", f"{new}[")
        text = head + body
    out = RecordError(text)
    out.path, out.line, out.column = e.path, e.line, e.column
    return out


def _from_xarray(
    obj: Any,
    speed: Optional[str],
    height: Optional[str],
    time: Optional[str],
    height_offset: float,
    fill: bool,
    source: Optional[str],
    sha256: Optional[str],
    decode: bool = False,
) -> Record:
    """:meth:`Record.from_xarray`, the record named `source` (default: the
    speed variable) with the SHA-256 `sha256` (default: of the values).
    With `decode`, `obj` is a file opened without decoding its times: the
    speed and its coordinates are decoded once their sizes are checked."""
    import xarray

    if isinstance(obj, xarray.Dataset):
        parts, name = _speed_of(obj, speed)
    elif isinstance(obj, xarray.DataArray):
        parts, name = (obj,), str(obj.name) if obj.name is not None else "the DataArray"
        _unit_check("speed variable", name, obj, _METRES_PER_SECOND, "m/s")
    else:
        raise TypeError(f"from_xarray: expected an xarray Dataset or DataArray, got {type(obj).__name__}")
    da = parts[0]
    label = f"speed variable `{name}`"
    tdim = _dim(da, time, ("time",), "time", "time", label)
    hdim = _dim(da, height, HEIGHT_NAMES, "height", "height", label)
    if tdim == hdim:
        raise ValueError(f"time= and height= name the same dimension `{tdim}`")
    # Other dimensions of size 1 (a station, a latitude) are dropped; larger ones must be selected.
    for d in da.dims:
        if d not in (tdim, hdim):
            if da.sizes[d] != 1:
                raise ValueError(
                    f"{label} has dimension `{d}` of size {da.sizes[d]} besides time and height: "
                    f"select one (obj.isel({d}=0))"
                )
            parts = tuple(p.isel({d: 0}, drop=True) for p in parts)
            da = parts[0]
    # The sizes from the dimensions, before a lazily opened (perhaps
    # compressed) variable is read into memory.
    _awe._check_array_size(da.sizes[tdim], da.sizes[hdim], source or name)
    if decode:
        parts = tuple(xarray.decode_cf(p.to_dataset(name="speed"))["speed"] for p in parts)
    da = parts[0] if len(parts) == 1 else np.hypot(*parts)
    heights = _coordinate(da, hdim, HEIGHT_NAMES)
    _unit_check("height coordinate", str(heights.name), heights, _METRES, "m")
    da = da.transpose(tdim, hdim)
    offset = float(height_offset)
    if not np.isfinite(offset):
        raise ValueError(f"height_offset = {_awe._num(offset)}: expected the ground's height (m, finite) on the height coordinate")
    h = _floats(f"height coordinate `{heights.name}`", np.asarray(heights.values)) - offset
    values = np.asarray(da.values)
    if len(h) > 1 and h[0] > h[-1]:  # a profile from the top down, as some lidars write it
        h, values = h[::-1], values[:, ::-1]
    t = _coordinate(da, tdim, ("time",))
    if t.dtype.kind == "O":
        raise ValueError(
            f"time coordinate `{t.name}` holds {type(t.values.flat[0]).__name__ if t.size else 'objects'} "
            "values (a non-standard calendar?): convert them to datetime64 (obj.convert_calendar('standard'))"
        )
    source = source or name
    names = (f"time coordinate `{t.name}`", f"height coordinate `{heights.name}`", label)
    try:
        return _record(t.values, h, values, fill, source, names, sha256)
    except RecordError as e:
        shown = (f"`{t.name}`", f"`{heights.name}`", f"`{name}`")
        # The heights as checked are the coordinate's less the offset: say so.
        note = f" (the height coordinate less height_offset = {_awe._num(offset)} m)" if offset else ""
        raise _renamed(e, source, list(zip(("times", "gates_m", "speeds"), shown)), note) from None


def to_xarray(self: Record) -> Any:
    """The record as an xarray Dataset with CF attributes.

    Returns
    -------
    xarray.Dataset
        Variable ``wind_speed`` (time, height) in m s-1 (standard name
        ``wind_speed``, NaN = missing), coordinates ``time`` (datetime64, UTC;
        a record in plain seconds counts from 1970-01-01) and ``height``
        (m above ground, standard name ``height``). ``Record.from_xarray``
        reads it back, and ``ds.to_netcdf(path)`` writes a file that
        :func:`read_record` reads.
    """
    import xarray

    import pandas

    times = pandas.to_datetime(np.asarray(self.times), unit="s").to_numpy()
    ds = xarray.Dataset(
        {"wind_speed": (("time", "height"), self.speeds)},
        coords={"time": times, "height": np.asarray(self.gates_m)},
        attrs={
            "Conventions": "CF-1.8",
            "title": "wind record",
            "source": self.source,
            "record_sha256": self.sha256,
            "interval_s": self.interval_s,
        },
    )
    ds["wind_speed"].attrs.update(units="m s-1", standard_name="wind_speed", long_name="horizontal wind speed")
    ds["height"].attrs.update(units="m", standard_name="height", long_name="height above ground", positive="up", axis="Z")
    ds["time"].attrs.update(standard_name="time", long_name="start of the interval (UTC)", axis="T")
    return ds


def _is_netcdf(path: str) -> bool:
    """Whether `path` names a netCDF file: by its ending, or by the first
    bytes of a regular file (a FIFO or a device is never opened here: that
    would block or read for ever; the text reader refuses it in words)."""
    try:
        regular = stat.S_ISREG(os.stat(path).st_mode)
    except OSError:
        return False  # the reader names the problem
    if not regular:
        return False
    if path.lower().endswith(NETCDF_SUFFIXES):
        return True
    try:
        with open(path, "rb") as f:
            head = f.read(8)
    except OSError:
        return False
    return any(head.startswith(m) for m in _NETCDF_MAGIC)


def _netcdf_engine(path: str, head: bytes) -> str:
    """The xarray engine for a netCDF file by its first bytes, or a
    RecordError that says what the file is when it is not one this reads."""
    import importlib.util

    if head.startswith(_NETCDF_MAGIC[3]):
        for engine, module in (("h5netcdf", "h5netcdf"), ("netcdf4", "netCDF4")):
            if importlib.util.find_spec(module) is not None:
                return engine
        raise RecordError(
            f"{path}: cannot be read as netCDF: a netCDF-4 (HDF5) file, which needs h5netcdf: "
            "install the extra [netcdf] (pip install \"awe-altitude[netcdf]\")"
        )
    if head.startswith(_NETCDF_MAGIC[:2]):
        return "scipy"
    if head.startswith(_NETCDF_MAGIC[2]):
        if importlib.util.find_spec("netCDF4") is not None:
            return "netcdf4"
        raise RecordError(
            f"{path}: cannot be read as netCDF: a netCDF-3 64-bit data (CDF-5) file, which scipy does not read: "
            "convert it to netCDF-4 (nccopy -k nc4) or install netCDF4"
        )
    try:
        text = b"\0" not in head and bool(head.decode("utf-8"))
    except UnicodeDecodeError as e:  # text whose last character the 512 bytes cut is text
        text = b"\0" not in head and e.start >= len(head) - 3
    what = (
        "it is text (a text record? name it .csv to read it by its content)"
        if text
        else "its first bytes are neither netCDF-3's `CDF` signature nor netCDF-4's HDF5 one"
    )
    raise RecordError(f"{path}: cannot be read as netCDF: not a netCDF file: {what}")


class _Truncated(Exception):
    """A netCDF-3 header that ends before it is complete."""


def _netcdf3_extent(f: Any) -> int:
    """The bytes a netCDF-3 file's header declares (header and data, at
    least), read from its header (classic, 64-bit offset or 64-bit data
    format; NetCDF Classic Format Specification)."""
    import struct

    size = os.fstat(f.fileno()).st_size

    def take(n: int) -> bytes:
        # A length past the file's end (a cut or a damaged header) is not read.
        if f.tell() + n > size:
            raise _Truncated()
        return f.read(n)

    version = take(4)[3]
    count_bytes = 8 if version == 5 else 4  # NON_NEG
    offset_bytes = 4 if version == 1 else 8  # OFFSET
    sizes = {1: 1, 2: 1, 3: 2, 4: 4, 5: 4, 6: 8, 7: 1, 8: 2, 9: 4, 10: 8, 11: 8}

    def count() -> int:
        return int.from_bytes(take(count_bytes), "big")

    def name() -> None:
        n = count()
        take((n + 3) // 4 * 4)

    def attributes() -> None:
        take(4)  # NC_ATTRIBUTE or ABSENT
        for _ in range(count()):
            name()
            nc_type = struct.unpack(">i", take(4))[0]
            n = count() * sizes.get(nc_type, 1)
            f.seek((n + 3) // 4 * 4, 1)

    numrecs = count()
    if numrecs == (1 << (8 * count_bytes)) - 1:
        numrecs = 0  # STREAMING: the records written so far, not declared
    take(4)  # NC_DIMENSION or ABSENT
    dims = []
    for _ in range(count()):
        name()
        dims.append(count())
    attributes()
    take(4)  # NC_VARIABLE or ABSENT
    end, records = f.tell(), []
    for _ in range(count()):
        name()
        ids = [count() for _ in range(count())]
        attributes()
        nc_type = struct.unpack(">i", take(4))[0]
        take(count_bytes)  # vsize (rounded, or a sentinel for large variables)
        begin = int.from_bytes(take(offset_bytes), "big")
        shape = [dims[i] if i < len(dims) else 0 for i in ids]
        one = sizes.get(nc_type, 1) * math.prod(n for n in shape if n)
        if shape and shape[0] == 0:  # a record variable: one slice per record
            records.append((begin, one))
        else:
            end = max(end, begin + one)
        end = max(end, f.tell())
    if records and numrecs:
        record_size = sum(one for _, one in records) if len(records) > 1 else records[0][1]
        end = max(end, max(begin + (numrecs - 1) * record_size + one for begin, one in records))
    return end


def _open_failure(path: str, head: bytes, size: int, e: BaseException) -> RecordError:
    """The RecordError of a netCDF file that xarray could not open: what the
    file is (truncated, damaged) rather than the backend's advice."""
    if head.startswith(_NETCDF_MAGIC[:3]):
        try:
            with open(path, "rb") as f:
                need = _netcdf3_extent(f)
        except _Truncated:
            return RecordError(f"{path}: cannot be read as netCDF: a truncated netCDF-3 file (it ends inside its header)")
        except (OSError, ValueError, OverflowError):
            need = 0
        if need > size:
            return RecordError(
                f"{path}: cannot be read as netCDF: a truncated netCDF-3 file "
                f"(its header declares {need} bytes, the file has {size})"
            )
        return RecordError(f"{path}: cannot be read as netCDF: a damaged netCDF-3 file ({type(e).__name__}: {e})")
    if "truncated" in str(e):
        return RecordError(f"{path}: cannot be read as netCDF: a truncated netCDF-4 file ({e})")
    return RecordError(f"{path}: cannot be read as netCDF: a damaged netCDF-4 file ({type(e).__name__}: {e})")


def _read_netcdf(path: str, fill: bool, resample: Optional[float], **names: Any) -> Record:
    """A netCDF record: a regular file within MAX_RECORD_BYTES (from its
    metadata), opened lazily without decoding its times (and without the
    indexes xarray builds by loading every dimension coordinate, where the
    installed xarray can), its declared sizes checked against the record's
    limits, then its times decoded."""
    import inspect

    import xarray

    if resample is not None:
        raise ValueError(
            f"{path}: resample= is for text records; resample a netCDF record in xarray "
            "(ds.resample(time='30min').mean()), then Record.from_xarray(ds)"
        )
    try:
        size = check_regular(path, MAX_RECORD_BYTES, "MAX_RECORD_BYTES").st_size
    except NotRegularFile as e:
        raise RecordError(f"{path}: {e}") from None
    with open(path, "rb") as f:
        head = f.read(512)
    engine = _netcdf_engine(path, head)
    lazy: dict = {"decode_times": False, "cache": False}
    if "create_default_indexes" in inspect.signature(xarray.open_dataset).parameters:
        lazy["create_default_indexes"] = False
    try:
        ds = xarray.open_dataset(path, engine=engine, **lazy)
    except Exception as e:  # each backend raises its own: OSError, ValueError, TypeError, IndexError, ...
        raise _open_failure(path, head, size, e) from None
    with ds:
        return _from_xarray(ds, fill=fill, source=path, sha256=_file_sha256(path), decode=True, **names)


def _file_sha256(path: str) -> str:
    """The SHA-256 of a file's bytes, read in chunks (as ``study.json`` reports a text record's)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def read_record(
    path: Any = None,
    fill: bool = False,
    resample: Optional[float] = None,
    *,
    speed: Optional[str] = None,
    height: Optional[str] = None,
    time: Optional[str] = None,
    height_offset: float = 0.0,
) -> Record:
    """Reads a wind record: a text record (format detected by content), a
    netCDF file (``.nc`` or netCDF content, through :meth:`Record.from_xarray`),
    or the embedded default season when `path` is None.

    Parameters
    ----------
    path : str or os.PathLike, optional
        The file.
    fill : bool
        Interpolate missing values.
    resample : float, optional
        Average a text record onto a fixed interval (s).
    speed, height, time, height_offset
        For a netCDF file: as :meth:`Record.from_xarray`.

    Raises
    ------
    RecordError
        Naming the path and, for text, the line and column.
    ValueError
        For a netCDF file whose variables or dimensions do not fit, named.
    """
    if path is not None:
        p = os.fspath(path)
        if _is_netcdf(p):
            return _read_netcdf(p, fill, resample, speed=speed, height=height, time=time, height_offset=height_offset)
        path = p
    if any(v is not None for v in (speed, height, time)) or height_offset:
        raise ValueError("speed=, height=, time= and height_offset= are for netCDF records")
    return _awe.read_record(path, fill, resample)


# The extension's class is given its constructors and conversions here;
# its stub (_awe.pyi) types them by these functions.
for _name, _attr in (
    ("from_arrays", staticmethod(from_arrays)),
    ("from_pandas", staticmethod(from_pandas)),
    ("to_pandas", to_pandas),
    ("from_xarray", staticmethod(from_xarray)),
    ("to_xarray", to_xarray),
):
    setattr(Record, _name, _attr)
