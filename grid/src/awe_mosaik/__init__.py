"""awe-mosaik: the AweTurbine FMU as a mosaik (API v3) simulator, over fmpy."""

from . import fmilog
from .fmu import ConfigError, FmuDescription, TurbineInstance
from .simulator import AweSim

__all__ = ["AweSim", "ConfigError", "FmuDescription", "TurbineInstance", "fmilog"]
__version__ = "0.1.0"
