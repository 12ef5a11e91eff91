"""Wall time of a full 62-day season of the AweTurbine FMU through fmpy,
next to fmpy's own overhead, and ramp against step motion: the figures the
book's FMU chapter (docs/guide/fmu.md) reports.

    .venv/bin/python examples/fmu_season_timing.py [--fmu target/fmu/AweTurbine.fmu]

Runs the internal controller (multiple sensors, expected energy) over the
default record with simulate_fmu at 1800 s and 60 s communication steps, a
bare loop of fmpy doStep calls at 60 s (the FMU's own cost plus the ctypes
call), and ramp motion at 600 s and 60 s for its season energy against step motion.
"""

import argparse
import time
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from awe_grid.record import at_gates, fmu_inputs, read_record

ROOT = Path(__file__).resolve().parent.parent
TAU = 1800.0
WIND = [f"wind[{i + 1}]" for i in range(18)]
START = {"controller": 2, "sensor": 2}  # expected energy, multiple sensors


def season(fmu, wind, step, motion=1):
    t0 = time.perf_counter()
    r = simulate_fmu(fmu, stop_time=wind.shape[0] * TAU, output_interval=step, input=fmu_inputs(wind, TAU, setpoint=150.0),
                     start_values={**START, "motion": motion}, output=["energy"])
    return time.perf_counter() - t0, r["energy"][-1], len(r) - 1


def bare_do_step(fmu, wind, step):
    """doStep calls only, the wind set at each interval start (no fmpy loop)."""
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="timing")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.setInteger([vr["controller"], vr["sensor"]], [START["controller"], START["sensor"]])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    refs = [vr[n] for n in WIND]
    per = int(TAU // step)
    t, calls = 0.0, 0
    t0 = time.perf_counter()
    for k in range(wind.shape[0]):
        slave.setReal(refs, list(wind[k]))
        for _ in range(per):
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            t += step
            calls += 1
    wall = time.perf_counter() - t0
    slave.terminate()
    slave.freeInstance()
    return wall, calls


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "AweTurbine.fmu"))
    ap.add_argument("--record", default=str(ROOT / "planner" / "data" / "default_record.csv"))
    args = ap.parse_args()
    wind = at_gates(read_record(args.record), 150.0 + 50.0 * np.arange(18))
    for step in (1800.0, 60.0):
        wall, energy, steps = season(args.fmu, wind, step)
        print(f"simulate_fmu, {step:.0f} s steps: {wall:.2f} s for {steps} steps "
              f"({1e6 * wall / steps:.1f} us per step), season energy {energy:.1f} kWh")
        if step == 60.0:
            step_energy = energy
    wall, calls = bare_do_step(args.fmu, wind, 60.0)
    print(f"bare fmpy doStep loop, 60 s steps: {wall:.2f} s for {calls} calls ({1e6 * wall / calls:.2f} us per call)")
    for step in (600.0, 60.0):
        _, ramp_energy, _ = season(args.fmu, wind, step, motion=2)
        print(f"ramp vs step season energy at {step:.0f} s steps: {(ramp_energy - step_energy) / abs(step_energy):+.3%}")


if __name__ == "__main__":
    main()
