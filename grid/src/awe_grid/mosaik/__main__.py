"""``python -m awe_grid.mosaik ADDR``: the AweSim simulator as a separate mosaik
process, e.g. ``{"AWE": {"cmd": "python -m awe_grid.mosaik %(addr)s"}}``."""

from .simulator import main

main()
