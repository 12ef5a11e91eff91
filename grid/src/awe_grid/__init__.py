"""awe-grid: the AweTurbine FMU in power-grid co-simulation, over fmpy.

This package is the core both co-simulation worlds share: the FMU wrapper
(:mod:`~awe_grid.fmu`, one process-wide FMI logger :mod:`~awe_grid.fmilog`),
the wind records (:mod:`~awe_grid.record`), a turbine's configuration
(:mod:`~awe_grid.turbine`) and the run settings' checks
(:mod:`~awe_grid.settings`), the example feeder (:mod:`~awe_grid.network`,
:mod:`~awe_grid.households`), the volt-watt controller and its scenario's
measures (:mod:`~awe_grid.voltwatt`), the figure and summary of a run
(:mod:`~awe_grid.report`), the example commands' shared options and exit
status (:mod:`~awe_grid.cli`), where the files are found (:mod:`~awe_grid.paths`)
and the one error type (:mod:`~awe_grid.errors`). Its two faces sit on top
and never import each other: :mod:`awe_grid.mosaik` (the mosaik simulators
and example world) and :mod:`awe_grid.helics` (the HELICS federates, their
runner and example). The core imports neither.
"""

from . import fmilog
from .errors import ConfigError
from .fmu import FmuDescription, TurbineInstance

__all__ = ["ConfigError", "FmuDescription", "TurbineInstance", "fmilog"]
__version__ = "0.1.0"
