"""awe-mosaik: the AweTurbine FMU as a mosaik (API v3) simulator, over fmpy."""

from .fmu import ConfigError, FmuDescription, TurbineInstance
from .simulator import AweSim

__all__ = ["AweSim", "ConfigError", "FmuDescription", "TurbineInstance"]
__version__ = "0.1.0"
