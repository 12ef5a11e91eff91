"""The volt-watt scenario in mosaik (METHOD.md 14): the AweTurbine on the weak
feeder (:func:`awe_grid.network.weak_feeder`) run five ways
(:data:`awe_grid.voltwatt.SCENARIO_RUNS`): no volt-watt, settled volt-watt
with the cap-blind and with the cap-aware planner (a same-time loop to the
settled cap at each epoch), and both with the next-interval loop
(:func:`awe_grid.voltwatt.run_modes`).

    python -m awe_grid.mosaik.voltwatt_scenario            # two days, out/volt_watt/mosaik/

Writes each run's ``results.csv`` and ``summary.json`` in ``OUT/<mode>/``,
``OUT/volt_watt.json`` (exported and curtailed energy, highest bus voltage,
time above 1.06 p.u., power flows) and ``OUT/volt_watt.png`` (voltage, cap
and altitude over the day of the highest voltage without volt-watt).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from ..voltwatt import IEEE1547_POINTS, SCENARIO_RUNS, VoltWattCurve, run_modes, modes_main
from .scenario import run_scenario


def run(out: str | Path = "out/volt_watt/mosaik", hours: float = 48.0, step: int = 600, **kw: Any) -> dict:
    """Runs the five ways; returns :func:`~awe_grid.voltwatt.run_modes`' measures."""
    import pandas as pd

    points = kw.pop("volt_watt_points", IEEE1547_POINTS)

    def one(mode: str, where: Path):
        volt_watt, timing = SCENARIO_RUNS[mode]
        run_scenario(out=where, hours=hours, step=step, feeder="weak", volt_watt=volt_watt, volt_watt_points=points,
                     volt_watt_timing=timing, figure=False, **kw)  # fmt: skip
        return pd.read_csv(where / "results.csv")

    return run_modes(one, Path(out), float(step), VoltWattCurve(tuple(points)).knee_pu)


def main(argv: list[str] | None = None) -> int:
    return modes_main(
        "python -m awe_grid.mosaik.voltwatt_scenario", __doc__.split("\n\n")[0], run, "out/volt_watt/mosaik", int, argv
    )


if __name__ == "__main__":
    sys.exit(main())
