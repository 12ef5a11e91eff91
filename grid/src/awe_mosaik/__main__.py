"""``python -m awe_mosaik ADDR``: the AweSim simulator as a separate mosaik
process, e.g. ``{"AWE": {"cmd": "python -m awe_mosaik %(addr)s"}}``."""

from .simulator import main

main()
