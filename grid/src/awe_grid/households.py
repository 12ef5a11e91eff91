"""Household loads from a daily profile: what a household on the example
feeder consumes at a given hour, the same in both worlds (the mosaik
``Household`` simulator, :mod:`awe_grid.mosaik.households`, and the HELICS
grid federate, :mod:`awe_grid.helics.feeder`).

A household with peak demand ``p_peak_mw`` (and ``q_peak_mvar``) consumes at
local hour ``h`` the peak times the profile factor at ``h`` (mod 24),
interpolated linearly between the hourly points (load sign convention:
positive = consumed).

The default profile, :data:`H0_SUMMER_WEEKDAY`, is a *stylised* residential
day shaped like the German BDEW H0 standard load profile for a summer weekday
(night trough around 03:00-04:00, a late-morning and midday plateau, the
evening peak at 20:00), normalised to a peak of 1. It is hand-made for the
example (24 hourly values, listed below), not the BDEW data set itself; give
your own 24 factors with the ``profile`` parameter of the mosaik simulator.
"""

from __future__ import annotations

#: Factor of the peak demand at hour 0, 1, ..., 23 (local time), interpolated linearly.
H0_SUMMER_WEEKDAY = [
    0.45, 0.37, 0.33, 0.31, 0.31, 0.34, 0.45, 0.58, 0.64, 0.66, 0.68, 0.74,
    0.80, 0.76, 0.68, 0.63, 0.64, 0.72, 0.85, 0.95, 1.00, 0.97, 0.82, 0.62,
]  # fmt: skip


def profile_factor(profile: list[float], hour: float) -> float:
    """Linear interpolation of the 24 hourly ``profile`` values at ``hour`` (wraps at 24)."""
    h = hour % 24.0
    i = int(h)
    frac = h - i
    return profile[i] * (1.0 - frac) + profile[(i + 1) % 24] * frac


def household_load(p_peak_mw: float, q_peak_mvar: float, profile: list[float], hour: float) -> tuple[float, float]:
    """Demand ``(P in MW, Q in MVAr)`` of a household with the given peak at
    local ``hour`` (the peak times :func:`profile_factor`)."""
    f = profile_factor(profile, hour)
    return (p_peak_mw * f, q_peak_mvar * f)
