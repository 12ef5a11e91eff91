"""The mosaik face of awe-grid: the AweTurbine FMU as a mosaik (API v3)
simulator (:mod:`~awe_grid.mosaik.simulator`, ``AweSim``), the simulators of
the example world around it (a wind profile, households, a monitor) and the
example scenario (:mod:`~awe_grid.mosaik.scenario`, ``awe-mosaik-scenario``).
``python -m awe_grid.mosaik ADDR`` runs the simulator as its own process
(``awe-mosaik-sim``)."""

from .simulator import AweSim

__all__ = ["AweSim"]
