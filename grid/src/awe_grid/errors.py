"""The error of a configuration that is refused before anything runs.

Every check of both worlds (the settings, the FMU and its parameters, the
wind record, the feeder) raises :class:`ConfigError`, so that a caller
catches one type whatever it got wrong; the example scenarios' console
scripts turn it into exit status 2 (:func:`awe_grid.cli.scenario_main`).
"""

from __future__ import annotations


class ConfigError(ValueError):
    """A configuration error found before the simulation starts."""
