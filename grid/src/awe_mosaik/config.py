"""Turbine configuration shared by every co-simulation adapter of the FMU.

The mosaik simulator (:mod:`awe_mosaik.simulator`) and the HELICS turbine
federate (:mod:`awe_helics.turbine`) configure the FMU the same way: the wind
record's gate heights become ``gate_height``, the forecast's Sigma is
estimated from the record as ``awe run`` does unless given, and the
co-simulation's communication step must divide the FMU's planning interval
``tau``. Written once here so that both adapters refuse and accept the same
configurations.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

from .fmu import GATES, ConfigError, FmuDescription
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


def check_step(step_s: float, tau: float, what: str) -> int:
    """Checks that a communication step divides ``tau``; returns ``tau / step_s``.

    Parameters
    ----------
    step_s
        The co-simulation's step (s).
    tau
        The FMU's planning interval (s).
    what
        How the step is named in the error, e.g. ``"mosaik step of 420 s"``.

    Raises
    ------
    ConfigError
        When ``step_s`` is not positive or ``tau / step_s`` is not a whole
        number; the message lists steps that would do.
    """
    ratio = tau / step_s if step_s > 0 else math.nan
    if not math.isfinite(ratio) or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
        divisors = [d for d in (60, 300, 600, 900, 1800, 3600) if d <= tau and abs(tau / d - round(tau / d)) < 1e-9]
        raise ConfigError(
            f"the {what} does not divide the FMU's planning interval tau = {tau:g} s; "
            f"use a step that divides it" + (f", e.g. {', '.join(f'{d} s' for d in divisors)}" if divisors else "")
        )
    return int(round(ratio))
