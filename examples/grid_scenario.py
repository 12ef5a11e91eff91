#!/usr/bin/env python3
"""The grid co-simulation example: two days of the default record, the
AweTurbine FMU on the CIGRE LV feeder (mosaik + mosaik-pandapower-2).

    .venv/bin/python examples/grid_scenario.py [--hours 48] [--out out/grid] ...

Same as ``awe-mosaik-scenario`` / ``python -m awe_grid.mosaik.scenario``;
see grid/README.md. Needs ``pip install -e grid`` (grid/requirements.txt)
and the FMU (scripts/package-fmu).
"""

import sys

from awe_grid.mosaik.scenario import main

if __name__ == "__main__":
    sys.exit(main())
