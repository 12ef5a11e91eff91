"""The HELICS face of awe-grid: the AweTurbine FMU in a HELICS federation.

Three value federates around ``helics_broker``: :mod:`awe_grid.helics.wind`
replays a wind record, :mod:`awe_grid.helics.turbine` runs the FMU (over fmpy,
through :mod:`awe_grid.fmu`) and publishes net power, altitude and energy
with their units, :mod:`awe_grid.helics.feeder` solves the example's pandapower
feeder with the turbine's power. :mod:`awe_grid.helics.federation` starts and
supervises the processes; :mod:`awe_grid.helics.scenario` is the example
(``awe-helics-scenario``). Time semantics and exit codes:
:mod:`awe_grid.helics.common`.
"""

from .federation import (
    FederateFailed,
    FederationConfig,
    FederationError,
    FederationRun,
    FederationTimeout,
    run_federation,
)

__all__ = [
    "FederateFailed",
    "FederationConfig",
    "FederationError",
    "FederationRun",
    "FederationTimeout",
    "run_federation",
]
