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
from .voltwatt import NO_CAP_KW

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


class SettlingTurbine:
    """A turbine whose interval can be flown again with another cap: the
    turbine side of the settled volt-watt loop (:class:`awe_grid.voltwatt.SettledCap`),
    the same in both worlds.

    The FMU samples ``export_limit`` at each planning epoch, at the end of
    the communication step that reaches it, and holds it over the interval
    that follows (METHOD.md 14). So before each step that ends at an epoch
    the FMU's state is saved (fmi2GetFMUstate) and the input set to the
    first trial, none; a trial of another cap ``c`` at the epoch restores
    that state, flies the step again with ``export_limit = c`` (the outputs
    of that step are the previous interval's and do not change) and then the
    epoch's own first step. At ``t = 0`` the launch interval's cap is the
    one the FMU samples at its initialization, so a trial there makes a
    fresh instance with that cap (``make(c)``). The last trial flown is the
    committed one: its steps are the ones a flight with the committed caps
    gives, bit for bit, but for what the step reaching an epoch reports of
    the next interval's plan (``planned_altitude``: its first trial's, the
    committed plan is what the next step flies).

    ``make(export_limit_kw)`` builds the FMU instance (``None``: the FMU's
    default, no cap); ``step_s`` divides ``tau``.
    """

    def __init__(self, make: Any, tau: float, step_s: float) -> None:
        self.make = make
        self.per = int(round(tau / step_s))
        self.step_s = float(step_s)
        self.inst = make(None)
        self.i = -1  # the current communication step
        self.wind: list[float] = []
        self._prev: tuple[Any, list[float]] | None = None  # state and wind before the step that reached this epoch
        self._next: tuple[Any, list[float]] | None = None  # the same for the coming epoch

    @property
    def at_epoch(self) -> bool:
        """Whether the current step starts a planning interval (its cap can be tried)."""
        return self.i % self.per == 0

    def _drop(self, saved: tuple[Any, list[float]] | None) -> None:
        if saved is not None:
            self.inst.free_state(saved[0])

    def _fly(self, wind: list[float]) -> dict[str, float]:
        if (self.i + 1) % self.per == 0:
            # this step ends at an epoch: keep the state before it for that epoch's trials
            self._drop(self._next)
            self._next = (self.inst.get_state(), list(wind))
            self.inst.set_export_limit(NO_CAP_KW)
        self.inst.set_wind(wind)
        self.inst.do_step(self.step_s)
        return self.inst.outputs()

    def step(self, wind: list[float]) -> dict[str, float]:
        """Flies the next communication step (at an epoch: its first trial, no cap); returns the FMU's outputs."""
        self.i += 1
        if self.at_epoch:
            self._drop(self._prev)
            self._prev, self._next = self._next, None
        self.wind = list(wind)
        return self._fly(self.wind)

    def retry(self, cap_kw: float) -> dict[str, float]:
        """Flies the current step again, its interval under ``cap_kw``; returns the FMU's outputs."""
        if self.i < 0 or not self.at_epoch:
            raise RuntimeError(f"step {self.i}: a cap can be tried only at a planning epoch (every {self.per} steps)")
        if self.i == 0:
            self._drop(self._next)
            self._next = None
            self.inst.free()
            self.inst = self.make(cap_kw)
        else:
            assert self._prev is not None
            state, wind = self._prev
            self.inst.set_state(state)
            self.inst.set_export_limit(cap_kw)
            self.inst.set_wind(wind)
            self.inst.do_step(self.step_s)
        return self._fly(self.wind)

    def free(self) -> None:
        """Frees the saved states and the instance."""
        for saved in (self._prev, self._next):
            try:
                self._drop(saved)
            except Exception:
                pass  # an instance that failed frees its states with itself
        self._prev = self._next = None
        self.inst.free()
