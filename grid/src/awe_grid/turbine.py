"""A turbine's configuration, the same in every co-simulation adapter of the FMU.

The mosaik simulator (:mod:`awe_grid.mosaik.simulator`) and the HELICS turbine
federate (:mod:`awe_grid.helics.turbine`) configure the FMU the same way: the wind
record's gate heights become ``gate_height``, the forecast's Sigma is
estimated from the record as ``awe run`` does unless given, and ``tau`` is
read from the parameters or the FMU's default. Written once here so that both
worlds fly the same turbine from the same parameters.
"""

from __future__ import annotations

from typing import Any, Mapping

from .errors import ConfigError
from .fmu import GATES, FmuDescription
from .record import Record, estimate_sigma

#: The forecast's covariance parameters, estimated from the record unless given.
SIGMA_PARAMS = ("sigma_hh", "sigma_ht", "sigma_tt")


def turbine_scalars(desc: FmuDescription, params: Mapping[str, Any], record: Record | None) -> dict[str, Any]:
    """Validates FMU parameters and expands them to the FMU's scalar names.

    Parameters
    ----------
    desc
        The FMU's model description.
    params
        FMU parameters by model-description name (see
        :meth:`FmuDescription.resolve`); no ``gate_height`` when ``record`` is
        given.
    record
        The wind record that drives the turbine, or None. Its gate heights
        become ``gate_height``; without ``sigma_*`` parameters the forecast's
        Sigma is estimated from the whole record over its operating gates
        (``h_min`` .. ``h_max``), as ``awe run`` does for the record it is given.

    Returns
    -------
    dict
        Scalar variable name -> value, ready for :class:`TurbineInstance`.

    Raises
    ------
    ConfigError
        Unknown names, values out of bounds, a record without the FMU's 18
        gates or a record together with ``gate_height``.
    """
    fmu_params = dict(params)
    if record is not None:
        if len(record.heights_m) != GATES:
            raise ConfigError(
                f"wind record {record.path} has {len(record.heights_m)} gates; the FMU has {GATES} wind inputs"
            )
        if "gate_height" in fmu_params or any(k.startswith("gate_height[") for k in fmu_params):
            raise ConfigError("give either 'record' (its gate heights are used) or 'gate_height', not both")
        fmu_params["gate_height"] = [float(h) for h in record.heights_m]
    scalars = desc.resolve(fmu_params)
    if record is not None and not any(k in scalars for k in SIGMA_PARAMS):
        start = desc.start_value
        h_lo = float(scalars.get("h_min", start("h_min")))
        h_hi = float(scalars.get("h_max", start("h_max")))
        sigma = estimate_sigma(record, h_lo, h_hi)
        scalars.update(desc.resolve(dict(zip(SIGMA_PARAMS, sigma))))
    return scalars


def tau_of(desc: FmuDescription, scalars: Mapping[str, Any]) -> float:
    """The planning interval ``tau`` (s) of a configured turbine."""
    return float(scalars.get("tau", desc.start_value("tau")))
