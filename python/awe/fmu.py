"""The package's FMUs (FMI 2.0 and FMI 3.0 Co-Simulation, shipped inside the
wheel) and running them in fmpy from a record: :func:`path`,
:func:`input_table` and :func:`simulate`, which takes enumerations by name,
feeds FMI 3's ``wind`` array (fmpy 0.3's input table cannot hold an array
input), sets the forecast's Sigma of the record as ``awe run`` estimates it,
and returns one row per interval with the columns of ``awe run
--trajectory``, so that its ``net_kw`` is :func:`awe.run`'s."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _awe
from ._awe import Params, Record
from .files import MAX_FMU_BYTES, MAX_TABLE_BYTES, NotRegularFile, check_regular, read_regular

__all__ = ["path", "input_table", "simulate", "simulate_fmu", "feeder", "GATES", "OUTPUTS"]

#: Gates of the FMUs' wind input (``wind[1]`` .. ``wind[18]`` in FMI 2, the array ``wind`` in FMI 3).
GATES = 18
#: The FMUs' per-interval outputs and the trajectory column each becomes.
OUTPUTS = {
    "altitude": "altitude_m",
    "move": "move_km",
    "hub_wind": "wind_m_s",
    "p1": "p1_kw",
    "p2": "p2_kw",
    "p3": "p3_kw",
    "net_power": "net_kw",
    "energy": "energy_kwh",
    "moves": "moves",
}
#: The file of each FMI version, in the package's folder ``fmus/``.
_FILES = {2: "AweTurbine.fmu", 3: "AweTurbine-fmi3.fmu"}
#: awe.Params keys and the FMU parameters they set (tau_s is the FMU's tau).
_PARAMS = {
    "h_min": "h_min",
    "h_max": "h_max",
    "r_max": "r_max",
    "tau_s": "tau",
    "v_r": "v_r",
    "k1": "k1",
    "k2": "k2",
    "k3": "k3",
    "v_cap": "v_cap",
    "h_start": "h_start",
    "horizon": "horizon",
    "samples": "samples",
    "power_table": "power_table",
}


def path(version: int = 2) -> Path:
    """The FMU of FMI `version` shipped in the package.

    Parameters
    ----------
    version : {2, 3}
        FMI 2.0 (``AweTurbine.fmu``, scalar ``wind[i]`` inputs) or FMI 3.0
        (``AweTurbine-fmi3.fmu``, the array ``wind``).

    Returns
    -------
    pathlib.Path
        The file, inside the installed package.

    Raises
    ------
    ValueError
        For another version.
    FileNotFoundError
        When the package was built without its FMUs (a wheel built before
        ``scripts/package-fmu``).
    """
    if version not in _FILES:
        raise ValueError(f"version={version!r}: expected 2 (FMI 2.0) or 3 (FMI 3.0)")
    p = Path(__file__).resolve().parent / "fmus" / _FILES[version]
    if not p.is_file():
        raise FileNotFoundError(
            f"{p}: this build of the package has no FMU; build the FMUs first (scripts/package-fmu), "
            "then the package (scripts/common.sh: install_python_package or build_wheel)"
        )
    return p


def _version(version: Any) -> int:
    if version not in _FILES:
        raise ValueError(f"version={version!r}: expected 2 (FMI 2.0) or 3 (FMI 3.0)")
    return int(version)


def _record(record: Union[Record, str, None]) -> Record:
    from .records import read_record

    if isinstance(record, Record):
        return record
    return read_record(record)


def _params(params: Union[Params, Dict[str, Any], None]) -> Params:
    """`params` checked as :func:`awe.run` checks it (a key that is not a
    parameter name, such as ``{1: 2}``, is named)."""
    return _awe._params(dict(params) if isinstance(params, Mapping) else params)


def _gates(rec: Record, p: Params) -> np.ndarray:
    """The record's gate indices the FMU's 18 inputs take: all of them, or its operating gates."""
    h = np.asarray(rec.gates_m)
    if len(h) == GATES:
        return np.arange(GATES)
    operating = np.flatnonzero((h >= p.h_min) & (h <= p.h_max))
    if len(operating) == GATES:
        return operating
    raise ValueError(
        f"record {rec.source}: {len(h)} gates, {len(operating)} of them within [h_min, h_max] = "
        f"[{_awe._num(p.h_min)}, {_awe._num(p.h_max)}] m; the FMU takes the wind at {GATES} gates"
    )


def input_table(
    record: Union[Record, str, None] = None,
    version: int = 2,
    setpoint: Optional[npt.ArrayLike] = None,
    params: Union[Params, Dict[str, Any], None] = None,
) -> np.ndarray:
    """The fmpy input of the FMU from a record: one row per interval start.

    Parameters
    ----------
    record : Record, str or None
        The record (a path, or None for the embedded default season); its
        wind at 18 gates (all of its gates, or those within the parameters'
        ``[h_min, h_max]``).
    version : {2, 3}
        FMI version.
    setpoint : sequence of float, optional
        The external controller's altitude per interval (m).
    params : Params or dict, optional
        For ``h_min`` / ``h_max`` (which gates) and ``tau_s`` (the times).

    Returns
    -------
    numpy.ndarray
        A structured array: ``time`` (s from the record's start, a multiple
        of ``tau_s``), then for FMI 2 ``wind[1]`` .. ``wind[18]`` (the
        ``input`` of ``fmpy.simulate_fmu``; the inputs are discrete, so fmpy
        holds each row over its interval), for FMI 3 one field ``wind`` of 18
        values (fmpy 0.3's input table cannot hold an array input:
        :func:`simulate` feeds it); ``altitude_setpoint`` when given.

    Raises
    ------
    ValueError
        For a record whose gates do not give 18, or a setpoint of another length.
    """
    version = _version(version)
    rec, p = _record(record), _params(params)
    wind = np.asarray(rec.speeds)[:, _gates(rec, p)]
    k = wind.shape[0]
    fields: List[Any] = [("time", np.float64)]
    if version == 2:
        fields += [(f"wind[{i + 1}]", np.float64) for i in range(GATES)]
    else:
        fields.append(("wind", np.float64, (GATES,)))
    altitudes = None if setpoint is None else np.asarray(setpoint, dtype=np.float64)
    if altitudes is not None:
        if altitudes.shape != (k,):
            raise ValueError(f"setpoint has shape {altitudes.shape}; expected one altitude per interval ({k},)")
        fields.append(("altitude_setpoint", np.float64))
    table = np.zeros(k, dtype=fields)
    table["time"] = p.tau_s * np.arange(k)
    if version == 2:
        for i in range(GATES):
            table[f"wind[{i + 1}]"] = wind[:, i]
    else:
        table["wind"] = wind
    if altitudes is not None:
        table["altitude_setpoint"] = altitudes
    return table


def _enumerations(model_description: Any) -> Dict[str, Dict[str, int]]:
    """Enumeration items by type name, from the FMU's own model description."""
    return {t.name: {i.name: int(i.value) for i in t.items} for t in model_description.typeDefinitions if t.items}


def _item(kinds: Dict[str, Dict[str, int]], type_name: str, argument: str, value: str) -> int:
    items = kinds[type_name]
    name = value.replace("-", "_")
    if name not in items:
        raise ValueError(f"{argument}={value!r}: expected one of {', '.join(items)}")
    return items[name]


def simulate(
    record: Union[Record, str, None] = None,
    version: int = 2,
    sensor: str = "multiple",
    controller: str = "external",
    params: Union[Params, Dict[str, Any], None] = None,
    step: Optional[float] = None,
    alpha: Optional[float] = None,
    setpoint: Optional[Sequence[float]] = None,
    motion: str = "step",
    forecast: Optional[str] = None,
    fitted: Optional[Dict[str, Any]] = None,
) -> Any:
    """Runs the package's FMU over a record in fmpy.

    Parameters
    ----------
    record : Record, str or None
        The record (a path, or None for the embedded default season).
    version : {2, 3}
        FMI version.
    sensor : {"single", "multiple", "remote"}
        Sensor configuration (of the internal controller).
    controller : str
        ``external`` (fly `setpoint`), or the internal planner's objective:
        ``expected_energy`` (``ee``), ``ucb`` (needs `alpha`) or
        ``probability_of_improvement`` (``pi``); ``-`` or ``_`` alike.
    params : Params or dict, optional
        Parameters (default: METHOD.md's table); ``tau_s`` is the FMU's
        ``tau``; a ``power_table`` read from a file goes to the FMU's
        ``power_table`` parameter as that file's absolute path (a table
        given as a DataFrame or arrays has no file: ValueError).
    step : float, optional
        Communication step (s), a divisor of ``tau_s`` (default: ``tau_s``).
    alpha : float, optional
        UCB quantile level.
    setpoint : sequence of float, optional
        The external controller's altitude per interval (m), e.g. an
        ``awe.run(...).trajectory["altitude_m"]``.
    motion : {"step", "ramp"}
        How the altitude moves between gates.
    forecast : {"persistence", "memory", "shear", "gpkf"}, optional
        The FMU's forecast (default: persistence, or the model of
        `fitted`); shear and gpkf are fitted on the whole record
        (:func:`awe.fit_forecast`) unless `fitted` gives their values.
    fitted : dict, optional
        Fitted values as :func:`awe.fit_forecast` returns them, set as the
        FMU's parameters of the same names (for shear, its Sigma_b as
        ``sigma_hh``, ``sigma_ht``, ``sigma_tt``).

    Returns
    -------
    pandas.DataFrame
        One row per interval (the FMU's outputs at its end): ``k``, ``time``
        (the interval's start, UTC), ``altitude_m``, ``move_km``,
        ``wind_m_s``, ``p1_kw``, ``p2_kw``, ``p3_kw``, ``net_kw``,
        ``energy_kwh`` (cumulative) and ``moves``. With the record's Sigma
        (set from :func:`awe.estimate_sigma`) its ``net_kw`` is that of
        :func:`awe.run` with the same sensor, objective and parameters.

    Raises
    ------
    ValueError
        For a bad name, a missing setpoint or alpha, or a record that does not fit.
    ImportError
        Without fmpy (``pip install fmpy``).
    """
    import pandas
    from fmpy import read_model_description

    version = _version(version)
    rec, p = _record(record), _params(params)
    fmu = str(path(version))
    md = read_model_description(fmu)
    kinds = _enumerations(md)
    if controller.replace("-", "_") in ("ee", "pi"):
        controller = {"ee": "expected_energy", "pi": "probability_of_improvement"}[controller.replace("-", "_")]
    ctl = _item(kinds, "Controller", "controller", controller)
    external = ctl == kinds["Controller"]["external"]
    if external and setpoint is None:
        raise ValueError("controller='external' flies setpoint=: give one altitude per interval (m)")
    if not external and setpoint is not None:
        raise ValueError(f"setpoint= is for controller='external', not {controller!r}")
    if ctl == kinds["Controller"]["ucb"] and alpha is None:
        raise ValueError("the ucb controller needs alpha (alpha=)")
    table = input_table(rec, version, setpoint, p)
    gates = np.asarray(rec.gates_m)[_gates(rec, p)]
    tau = p.tau_s
    step = tau if step is None else float(step)
    if not (np.isfinite(step) and step > 0 and abs(tau / step - round(tau / step)) < 1e-9):
        raise ValueError(f"step={step!r}: expected a divisor of tau_s = {_awe._num(tau)} s")
    given = p.to_dict()
    unknown = [k for k, v in given.items() if k not in _PARAMS and v is not None]
    if unknown:
        raise ValueError(f"params: the FMU has no parameter for {', '.join(unknown)}; simulate it with awe.run")
    hh, ht, tt = _awe.estimate_sigma(rec, p)
    start: Dict[str, Any] = {_PARAMS[k]: v for k, v in given.items() if k in _PARAMS and v is not None}
    if "power_table" in start:
        start["power_table"] = _table_file(p)
    start.update(
        sensor=_item(kinds, "Sensor", "sensor", sensor),
        controller=ctl,
        motion=_item(kinds, "Motion", "motion", motion),
        sigma_hh=hh,
        sigma_ht=ht,
        sigma_tt=tt,
    )
    if alpha is not None:
        start["alpha"] = float(alpha)
    start.update(_forecast_start(kinds, rec, p, forecast, fitted, gates, version))
    if version == 2:
        start.update({f"gate_height[{i + 1}]": float(h) for i, h in enumerate(gates)})
    else:
        start["gate_height"] = [float(h) for h in gates]
    k = len(table)
    kw: Dict[str, Any] = {}
    if version == 2:
        if setpoint is None:
            # The internal controller ignores the setpoint; a column of it
            # (the lowest gate, a valid value) keeps fmpy from warning that
            # the input is missing.
            table = input_table(rec, version, np.full(len(table), float(gates.min())), p)
        kw["input"] = table
    else:
        start["wind"] = [float(x) for x in table["wind"][0]]
        if setpoint is not None:
            start["altitude_setpoint"] = float(table["altitude_setpoint"][0])
        kw["step_finished"] = feeder(table, tau)
    result = simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=tau * k,
        output_interval=step,
        start_values=start,
        output=list(OUTPUTS),
        **kw,
    )
    # The rows at the end of each interval: they describe that interval.
    t = result["time"]
    k_end = np.rint(t / tau)
    ends = np.isclose(t, k_end * tau, rtol=0.0, atol=1e-9 * tau) & (k_end >= 1)
    rows = result[ends]
    frame = pandas.DataFrame({"k": np.arange(len(rows))})
    frame["time"] = pandas.to_datetime(np.asarray(rec.times)[: len(rows)], unit="s", utc=True)
    for name, column in OUTPUTS.items():
        frame[column] = rows[name]
    return frame


def _forecast_start(
    kinds: Dict[str, Dict[str, int]],
    rec: Record,
    p: Params,
    forecast: Optional[str],
    fitted: Optional[Dict[str, Any]],
    gates: np.ndarray,
    version: int,
) -> Dict[str, Any]:
    """The FMU's forecast parameters: the model, and the fitted values of
    shear or gpkf (given, checked as :func:`awe.run` checks them, or fitted
    on `rec` as a run fits them)."""
    if fitted is not None:
        # ValueError naming the value and its limit, as awe.run raises it
        _awe._check_run({"baseline": "omniscient"}, "dp", {"forecast": forecast, "fitted": fitted})
    model = forecast or (fitted["forecast"] if fitted is not None else "persistence")
    start: Dict[str, Any] = {"forecast": _item(kinds, "Forecast", "forecast", model)}
    if model not in ("shear", "gpkf"):
        return start
    values = fitted if fitted is not None else _awe.fit_forecast(rec, model, p)
    f = values["fit"]
    if model == "shear":
        start.update({k: float(f[k]) for k in ("shear_exponent", "sigma_hh", "sigma_ht", "sigma_tt")})
        return start
    start.update({k: float(f[k]) for k in ("gp_variance", "gp_length_height", "gp_length_time", "gp_noise")})
    start["gp_kernel"] = _item(kinds, "Kernel", "gp_kernel", f["gp_kernel"])
    # One value per operating gate; the FMU's gates outside [h_min, h_max] read none.
    by_height = dict(zip(values["heights_m"], f["climatology"]))
    climatology = [float(by_height.get(float(h), 0.0)) for h in gates]
    if version == 2:
        start.update({f"climatology[{i + 1}]": m for i, m in enumerate(climatology)})
    else:
        start["climatology"] = climatology
    return start


def _table_file(p: Params) -> str:
    """The absolute path of `p`'s power table file, for the FMU's
    ``power_table`` (which reads the file itself at initialization): the
    file `p` read, unchanged since."""
    import hashlib
    import os

    info = p.power()
    path = info["path"]
    try:
        data = read_regular(path, MAX_TABLE_BYTES, "MAX_TABLE_BYTES")
    except FileNotFoundError:
        raise ValueError(
            f"params: power_table = {path!r} is not a file: the FMU reads its power table from a file; "
            "write the table (v_m_s, then one column per height) and give its path"
        ) from None
    except OSError as e:  # NotRegularFile (a FIFO put in its place, a file grown past the limit) among them
        raise ValueError(f"params: power table {path}: {e}") from None
    if hashlib.sha256(data).hexdigest() != info["sha256"]:
        raise ValueError(f"params: power table {path} changed since it was read: read it again (awe.Params)")
    return os.path.abspath(path)


def simulate_fmu(fmu: Union[str, os.PathLike], **kwargs: Any) -> np.ndarray:
    """fmpy's ``simulate_fmu`` of the FMU file ``fmu``, unzipped into a
    temporary folder that is removed however the call ends.

    fmpy unzips an FMU file into a temporary folder of its own and removes it
    only when the simulation succeeds: a refused parameter or a failing step
    leaves it behind. This unzips it first and always removes the folder.

    Parameters
    ----------
    fmu : str or os.PathLike
        The FMU file (e.g. :func:`path`).
    **kwargs
        fmpy's ``simulate_fmu`` arguments.

    Returns
    -------
    numpy.ndarray
        fmpy's result.
    """
    from fmpy import extract
    from fmpy import simulate_fmu as fmpy_simulate_fmu

    try:
        check_regular(fmu, MAX_FMU_BYTES, "MAX_FMU_BYTES")
    except NotRegularFile as e:  # a FIFO would block the unzipping for ever
        raise ValueError(f"FMU {os.fspath(fmu)}: {e}") from None
    unzipdir = tempfile.mkdtemp(prefix="awe-fmu-")
    try:
        return fmpy_simulate_fmu(extract(os.fspath(fmu), unzipdir=unzipdir), **kwargs)
    finally:
        # ignore_errors: on Windows a library an aborted simulation did not
        # free stays locked; the folder is then left to the system
        shutil.rmtree(unzipdir, ignore_errors=True)


def feeder(table: np.ndarray, tau: float) -> Any:
    """fmpy's ``step_finished`` callback that sets FMI 3's ``wind`` array (and
    the setpoint) of the interval starting at each communication point, as
    fmpy holds a discrete input of an FMI 2 table.

    fmpy 0.3's input table cannot hold an array input (it stacks the signals
    of one type into one table and differences along the wrong axis), so the
    values of interval 0 go in as start values and those of interval k are
    set when the step ending at ``k * tau`` has finished.

    Parameters
    ----------
    table : numpy.ndarray
        An FMI 3 :func:`input_table` (fields ``wind``, optionally ``altitude_setpoint``).
    tau : float
        The interval (s).

    Returns
    -------
    callable
        ``step_finished(time, recorder)`` for ``fmpy.simulate_fmu``.
    """
    has_setpoint = "altitude_setpoint" in (table.dtype.names or ())
    refs: Dict[str, int] = {}

    def feed(time: float, recorder: Any) -> bool:
        k = int(round(time / tau))
        if abs(time - k * tau) <= 1e-9 * tau and 0 < k < len(table):
            if not refs:
                refs.update({v.name: v.valueReference for v in recorder.modelDescription.modelVariables})
            recorder.fmu.setFloat64([refs["wind"]], [float(x) for x in table["wind"][k]])
            if has_setpoint:
                recorder.fmu.setFloat64([refs["altitude_setpoint"]], [float(table["altitude_setpoint"][k])])
        return True

    return feed
