"""The volt-watt scenario as a HELICS federation (METHOD.md 14): the mosaik
scenario's five runs (:mod:`awe_grid.mosaik.voltwatt_scenario`) with the
grid federate running the volt-watt controller, the settled ones by
iterative time requests (:func:`awe_grid.voltwatt.run_modes`).

    python -m awe_grid.helics.voltwatt_scenario            # two days, out/volt_watt/helics/
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from ..voltwatt import IEEE1547_POINTS, SCENARIO_RUNS, VoltWattCurve, run_modes, modes_main
from .federation import FederationConfig
from .scenario import run_scenario


def run(out: str | Path = "out/volt_watt/helics", hours: float = 48.0, step: float = 600.0, **kw: Any) -> dict:
    """Runs the five ways; returns :func:`~awe_grid.voltwatt.run_modes`' measures."""
    import pandas as pd

    points = kw.pop("volt_watt_points", IEEE1547_POINTS)

    def one(mode: str, where: Path):
        volt_watt, timing = SCENARIO_RUNS[mode]
        config = FederationConfig(out=where, hours=hours, step_s=step, feeder="weak", volt_watt=volt_watt,
                                  volt_watt_points=points, volt_watt_timing=timing, **kw)  # fmt: skip
        run_scenario(config, figure=False)
        return pd.read_csv(where / "results.csv")

    return run_modes(one, Path(out), float(step), VoltWattCurve(tuple(points)).knee_pu)


def main(argv: list[str] | None = None) -> int:
    return modes_main(
        "python -m awe_grid.helics.voltwatt_scenario", __doc__.split("\n\n")[0], run, "out/volt_watt/helics", float, argv
    )


if __name__ == "__main__":
    sys.exit(main())
