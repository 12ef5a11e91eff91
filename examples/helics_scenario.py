#!/usr/bin/env python3
"""The HELICS example: two days of the default record, the AweTurbine FMU on
the CIGRE LV feeder as a HELICS federation (helics_broker + a wind, a
turbine and a grid federate, each its own process).

    .venv/bin/python examples/helics_scenario.py [--hours 48] [--step 600] [--out out/helics] ...

Same as ``awe-helics-scenario`` / ``python -m awe_grid.helics.scenario``; see
grid/README.md. Needs ``pip install -r grid/requirements.txt -e grid`` (the
pinned ``helics`` wheel ships the broker) and the FMU (scripts/package-fmu).
"""

import sys

from awe_grid.helics.scenario import main

if __name__ == "__main__":
    sys.exit(main())
