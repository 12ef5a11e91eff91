"""The package in its users' terms: records from and to xarray and netCDF
(netCDF-3 through scipy, netCDF-4 through h5netcdf), the result objects of
run / study / compare against the plain reports, and messages that name
Python arguments."""

import json
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import awe


@pytest.fixture(scope="module")
def season():
    return awe.read_record()


def test_to_xarray_carries_cf_attributes_and_round_trips(season):
    ds = season.to_xarray()
    assert ds["wind_speed"].dims == ("time", "height")
    assert ds["wind_speed"].attrs["units"] == "m s-1" and ds["wind_speed"].attrs["standard_name"] == "wind_speed"
    assert ds["height"].attrs["units"] == "m" and ds["height"].attrs["standard_name"] == "height"
    assert ds.attrs["Conventions"].startswith("CF-")
    assert ds["time"].values[0] == np.datetime64("2014-07-01T00:00:00")
    back = awe.Record.from_xarray(ds)
    assert np.array_equal(back.times, season.times) and np.array_equal(back.gates_m, season.gates_m)
    assert np.array_equal(back.speeds, season.speeds)
    # The DataArray alone, heights from the top down (as some lidars write them).
    flipped = ds["wind_speed"].isel(height=slice(None, None, -1))
    assert np.array_equal(awe.Record.from_xarray(flipped).speeds, season.speeds)


@pytest.mark.parametrize("engine, extension", [("scipy", "nc"), ("h5netcdf", "nc4")])
def test_netcdf_round_trip_gives_the_same_study(tmp_path, season, engine, extension):
    path = tmp_path / f"season.{extension}"
    season.to_xarray().to_netcdf(path, engine=engine)
    rec = awe.read_record(path)
    assert rec.source == str(path)
    assert np.array_equal(rec.speeds, season.speeds) and np.array_equal(rec.times, season.times)
    # The record's SHA-256 is its file's, as for a text record.
    import hashlib

    assert rec.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    # The same study of the file and of the record (on its first 4 days: a study in a second).
    short = path.with_name(f"short.{extension}")
    season.to_xarray().isel(time=slice(0, 192)).to_netcdf(short, engine=engine)
    first = awe.Record.from_arrays(season.times[:192], season.gates_m, season.speeds[:192])
    args = dict(alphas="0.6:0.6:0.1", bootstrap=0, threads=1)
    got, want = awe.study(str(short), **args).report, awe.study(first, **args).report
    path = short
    assert got["record"]["path"] == str(path)
    for d in (got, want):
        del d["wall_time_s"], d["record"]
    assert got == want


def test_from_xarray_recognises_common_names_components_and_offsets(season):
    t = pd.to_datetime(season.times[:6], unit="s")
    h = season.gates_m
    speeds = season.speeds[:6]
    # u/v components, built from an angle so that hypot(u, v) is the speed to rounding.
    angle = np.linspace(0.0, 2.0 * np.pi, speeds.size).reshape(speeds.shape)
    u, v = speeds * np.cos(angle), speeds * np.sin(angle)
    for names in (("u", "v"), ("u_wind", "v_wind")):
        ds = xr.Dataset({names[0]: (("time", "z"), u), names[1]: (("time", "z"), v)}, coords={"time": t, "z": h})
        rec = awe.Record.from_xarray(ds)
        # hypot of a cos / sin split: a few ulps of the speed (< 1e-12 m/s).
        np.testing.assert_allclose(rec.speeds, speeds, rtol=0, atol=1e-12)
    # wspd over `alt` above sea level, with a station dimension of size 1 and an other variable.
    ds = xr.Dataset(
        {"wspd": (("station", "alt", "time"), speeds.T[None]), "temperature": (("time",), np.zeros(6))},
        coords={"time": t, "alt": h + 1600.0, "station": ["boulder"]},
    )
    rec = awe.Record.from_xarray(ds, height_offset=1600.0)
    assert np.array_equal(rec.gates_m, h) and np.array_equal(rec.speeds, speeds)
    # A lidar's gates along its slant `range`, with their heights as a coordinate: the heights count.
    ds = xr.Dataset(
        {"ws": (("time", "range"), speeds)}, coords={"time": t, "range": h * 1.25, "height": ("range", h)}
    )
    assert np.array_equal(awe.Record.from_xarray(ds).gates_m, h)
    # Names given explicitly; a numeric time in seconds.
    ds = xr.Dataset({"hws": (("t", "gate"), speeds)}, coords={"t": season.times[:6], "gate": h})
    rec = awe.Record.from_xarray(ds, speed="hws", height="gate", time="t")
    assert np.array_equal(rec.times, season.times[:6])


def test_from_xarray_names_what_does_not_fit(tmp_path, season):
    ds = season.to_xarray().isel(time=slice(0, 6))
    h4 = [150.0, 200.0, 250.0, 300.0]
    cases = [
        (ds.rename(wind_speed="temperature").drop_attrs(), ValueError, "no wind speed variable: expected one of `wind_speed`"),
        (ds.rename(height="level"), ValueError, "speed variable `wind_speed` has dimensions `time`, `level`, none a height"),
        (ds.expand_dims(station=3), ValueError, "has dimension `station` of size 3 besides time and height: select one"),
        (ds.assign(wind_speed=ds.wind_speed.assign_attrs(units="km/h")), ValueError, "speed variable `wind_speed` has units 'km/h'"),
    ]
    for data, kind, words in cases:
        with pytest.raises(kind) as e:
            awe.Record.from_xarray(data)
        assert words in str(e.value), str(e.value)
    with pytest.raises(ValueError, match=r"speed='ws': no variable of that name \(there are: `wind_speed`\)"):
        awe.Record.from_xarray(ds, speed="ws")
    # A bad value: the variable and its index, from the record's own checks.
    bad = ds.copy(deep=True)
    bad["wind_speed"][3, 2] = -1.0
    path = tmp_path / "bad.nc"
    bad.to_netcdf(path)
    with pytest.raises(awe.RecordError) as e:
        awe.read_record(path)
    assert str(e.value).startswith(f"{path}: `wind_speed`[3, 2] = -1: a speed (m/s) within [0, 120]"), str(e.value)
    assert e.value.path == str(path)
    # A missing value is filled on request, as in a text record.
    gap = ds.copy(deep=True)
    gap["wind_speed"][3, 2] = np.nan
    with pytest.raises(awe.RecordError, match="1 missing value"):
        awe.Record.from_xarray(gap)
    filled = awe.Record.from_xarray(gap, fill=True)
    assert filled.speeds[3, 2] == pytest.approx((ds.wind_speed[2, 2] + ds.wind_speed[4, 2]).item() / 2, rel=1e-12)
    # 1e8 intervals (a zero-stride view: no memory) refused from the
    # dimensions, before the values are read.
    huge = xr.DataArray(np.broadcast_to(1.0, (10**8, 4)), dims=("time", "height"), coords={"height": h4})
    with pytest.raises(awe.RecordError, match="MAX_INTERVALS"):
        awe.Record.from_xarray(huge)
    # Not netCDF at all, though named .nc; netCDF options on a text record.
    junk = tmp_path / "junk.nc"
    junk.write_text("time,150\n")
    with pytest.raises(awe.RecordError, match=f"{junk}: cannot be"):
        awe.read_record(junk)
    with pytest.raises(ValueError, match="speed=, height=, time= and height_offset= are for netCDF records"):
        awe.read_record(None, speed="ws")
    with pytest.raises(ValueError, match="resample= is for text records"):
        awe.read_record(path, resample=3600)


def test_study_result_tables_are_the_report(season):
    res = awe.study(alphas="0.6:0.8:0.2", bootstrap=100, threads=1)
    assert isinstance(res, dict) and res["scenarios"] is res.report["scenarios"]
    assert json.loads(res.to_json())["findings"] == res["findings"]
    sc = res.scenarios
    assert len(sc) == len(res["scenarios"]) == 9
    for row, want in zip(sc.itertuples(), res["scenarios"]):
        assert (row.sensor, row.mean_power_kw) == (want["sensor"], want["mean_power_kw"])
        assert (row.ci_lo, row.ci_hi) == tuple(want["ci95"])
    assert "ci95" not in sc.columns
    b = res.baselines
    assert b.loc["omniscient", "mean_power_kw"] == res["baselines"]["omniscient"]["mean_power_kw"]
    assert b.loc["fixed_best", "altitude_m"] == res["baselines"]["fixed_best"]["altitude_m"]
    assert len(res.ucb_sweep) == 6 and set(res.ucb_sweep.columns) >= {"sensor", "alpha", "mean_power_kw", "ci_lo", "ci_hi"}
    f = res.findings
    assert list(f["verdict"]) == [x["verdict"] for x in res["findings"]]
    for row, want in zip(f.itertuples(), res["findings"]):
        if want["ci95"] is None:
            assert math.isnan(row.ci_lo) and math.isnan(row.ci_hi)
        else:
            assert (row.ci_lo, row.ci_hi) == tuple(want["ci95"])
    page = res._repr_html_()
    assert "<table" in page and "Findings" in page and res["findings"][0]["claim"] in page


def test_run_and_compare_results(season):
    out = awe.run(season, sensor="multiple", objective="ee", bootstrap=100)
    assert out.metrics is out["metrics"] and out.ci95 == out["ci95"] and out.label == out["label"]
    t = out.trajectory
    assert str(t["time"].dt.tz) == "UTC"
    assert list(t["time"].map(pd.Timestamp.timestamp)) == list(season.times)
    assert out.metrics["mean_power_kw"] == pytest.approx(t["net_kw"].mean(), rel=1e-12)  # a mean, summed in two orders
    assert "<table" in out._repr_html_()
    first = awe.Record.from_arrays(season.times[:192], season.gates_m, season.speeds[:192])
    cmp = awe.compare(first, sensor="single", planners=["dp", "flow"], bootstrap=0)
    assert list(cmp.rows["planner"]) == ["dp", "flow"] and cmp.rows["mean_power_kw"].tolist() == [
        r["mean_power_kw"] for r in cmp["rows"]
    ]
    assert json.loads(cmp.to_json()) == cmp.report


def test_messages_name_python_arguments(tmp_path):
    with pytest.raises(ValueError) as e:
        awe.run(sensor="single", objective="ucb", bootstrap=0)
    assert str(e.value) == "the ucb objective needs alpha (alpha=)"
    gappy = tmp_path / "gap.csv"
    gappy.write_text("time,150,200\n0,1,2\n1800,1,\n3600,1,2\n")
    with pytest.raises(awe.RecordError) as e:
        awe.read_record(gappy)
    assert "(fill=True)" in str(e.value) and "--fill" not in str(e.value)
    uneven = tmp_path / "uneven.csv"
    uneven.write_text("time,150\n0,1\n1800,1\n4000,1\n")
    with pytest.raises(awe.RecordError) as e:
        awe.read_record(uneven)
    assert "(resample=SECONDS)" in str(e.value), str(e.value)
