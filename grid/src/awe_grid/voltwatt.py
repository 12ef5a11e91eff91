"""Volt-watt curtailment (METHOD.md 14): the controller that closes the loop
turbine -> grid -> controller -> turbine, written once for both worlds.

After each power flow the turbine bus's voltage ``V`` (p.u.) sets the cap
on the turbine's generated power for the next interval, IEEE 1547-2018's
default volt-watt curve: ``c = P_rated * f(V)``, ``f = 1`` for
``V <= 1.06``, linear to ``f = 0.2`` at ``V = 1.10``, ``0.2`` above (its
points configurable, :class:`VoltWattCurve`). ``P_rated`` is the largest
generated power of the turbine's model over the operating gates and the
speeds ``0 .. v_cap`` (:func:`rated_power_kw`: ``k1 min(v_r, v_cap)^3``,
100.05 kW for METHOD.md 2's model). The cap reaches the FMU's
``export_limit`` input, which the FMU samples at each planning epoch.

Also here: the scenario's measures of a run (:func:`measures`: exported and
curtailed energy, the highest bus voltage, the time above the curve's
knee) and its figure (:func:`plot_runs`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

from .errors import ConfigError

#: IEEE 1547-2018's default volt-watt points ``(V p.u., P / P_rated)``.
IEEE1547_POINTS: tuple[tuple[float, float], ...] = ((1.06, 1.0), (1.10, 0.2))

#: The cap value that means none (the FMU reads any value >= 1e30 so).
NO_CAP_KW = 1e30


@dataclass(frozen=True)
class VoltWattCurve:
    """A piecewise-linear volt-watt curve through ``points`` ``(V, f)``,
    held flat before the first and after the last point.

    Raises
    ------
    ConfigError
        Fewer than two points, voltages not finite and strictly increasing,
        or factors outside ``[0, 1]``.
    """

    points: tuple[tuple[float, float], ...] = IEEE1547_POINTS

    def __post_init__(self) -> None:
        pts = tuple((float(v), float(f)) for v, f in self.points)
        if len(pts) < 2:
            raise ConfigError(f"volt-watt curve {list(self.points)}: at least two points (V p.u., P / P_rated)")
        for j, (v, f) in enumerate(pts):
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"volt-watt point {j + 1}: V = {v!r} p.u. must be finite and > 0")
            if not (0.0 <= f <= 1.0):
                raise ConfigError(f"volt-watt point {j + 1}: P / P_rated = {f!r} must lie in [0, 1]")
            if j > 0 and not v > pts[j - 1][0]:
                raise ConfigError(f"volt-watt point {j + 1}: V = {v!r} p.u. must be above the previous point's")
        object.__setattr__(self, "points", pts)

    def factor(self, v_pu: float) -> float:
        """``f(V)``: the fraction of ``P_rated`` the turbine may generate."""
        if not math.isfinite(v_pu):
            raise ValueError(f"bus voltage {v_pu!r} p.u. is not finite")
        pts = self.points
        if v_pu <= pts[0][0]:
            return pts[0][1]
        for (v0, f0), (v1, f1) in zip(pts, pts[1:]):
            if v_pu <= v1:
                return f0 + (f1 - f0) * (v_pu - v0) / (v1 - v0)
        return pts[-1][1]

    @property
    def knee_pu(self) -> float:
        """The voltage above which the curve curtails (its last point at ``f = 1``)."""
        full = [v for v, f in self.points if f >= 1.0]
        return full[-1] if full else self.points[0][0]


@dataclass(frozen=True)
class VoltWatt:
    """The volt-watt controller of one turbine: ``cap_kw(V) = P_rated f(V)``."""

    p_rated_kw: float
    curve: VoltWattCurve = VoltWattCurve()

    def __post_init__(self) -> None:
        if not (math.isfinite(self.p_rated_kw) and self.p_rated_kw > 0):
            raise ConfigError(f"volt-watt P_rated = {self.p_rated_kw!r} kW must be finite and > 0")

    def cap_kw(self, v_pu: float) -> float:
        """The cap (kW) of the next interval after a power flow gave ``v_pu``."""
        return self.p_rated_kw * self.curve.factor(v_pu)


#: The two ways the volt-watt loop can close (:data:`VOLT_WATT_TIMINGS`).
#: ``next``: METHOD.md 14 as written, the power flow's voltage sets the cap
#: of the next interval (the controller answers one communication step
#: later, the FMU samples the cap at its next epoch). ``settled``: at each
#: planning epoch the world iterates the turbine's interval and the power
#: flow to the cap that the curve gives at the voltage that cap itself
#: produces (:class:`SettledCap`), as an inverter's volt-watt does within
#: seconds; the FMU flies the interval with that cap.
VOLT_WATT_TIMINGS = ("settled", "next")

#: The settled cap's tolerance (kW): the search stops when the cap and the
#: curve at the voltage it produces differ by at most this much, a
#: millionth of the 100 kW turbine's rated power and some five times what
#: pandapower's own convergence (1e-8 MVA of mismatch, about 2e-5 kW of the
#: curve at its 2000 kW/p.u. slope) can resolve.
SETTLE_TOL_KW = 1e-4
#: The narrowest bracket (kW) the search splits: below it the curve at the
#: cap jumps instead of crossing it (the cap-aware planner flies another
#: gate on either side), and the search takes the bracket's lower end.
SETTLE_WIDTH_KW = 1e-6
#: The most power flows the search runs for one epoch (the bracket halves at
#: least every second one: 80 kW to SETTLE_WIDTH_KW in 2 x 27 of them).
MAX_SETTLE_ITERATIONS = 80


class SettledCap:
    """The settled volt-watt cap of one planning epoch: a root of
    ``h(c) = g(c) - c`` with ``g(c) = P_rated f(V(c))``, ``V(c)`` the turbine
    bus's voltage when the turbine flies the interval's first communication
    step with the cap ``c``. Written once for both worlds: the world runs the
    trials it asks for, in its order, and reports each voltage.

    The first trial is no cap (:data:`NO_CAP_KW`: ``P_rated`` is the largest
    ``P_gen``, so it binds nothing and counts as ``c = P_rated``). When the
    curve at that voltage allows the rated power the search ends there.
    Otherwise the root lies in ``[P_rated f_min, P_rated]`` (``g`` never
    falls below ``P_rated f_min``), the second trial is the curve's cap at
    the uncapped voltage (what the next-interval mode would send), and the
    bracket closes by regula falsi (Illinois) with bisection whenever a step
    leaves it less than halved. With the cap-blind planner ``g`` is
    continuous and non-increasing in ``c`` (more cap, more power, a higher
    voltage) and the root is unique; so a simple iteration ``c <- g(c)``
    would oscillate where the curve's slope times the feeder's ``dV/dP``
    exceeds 1 (about 2.4 on the weak feeder), which bracketing does not.
    The cap-aware planner may choose another gate for another cap, so
    ``g`` may jump across the diagonal: the bracket then closes on the jump
    and the search commits its lower end (a cap whose voltage the curve
    allows: ``g(c) >= c``), flagged by :attr:`residual_kw` above
    :data:`SETTLE_TOL_KW`.

    The last trial the search asks for is always the committed one, so the
    world's state after it is the committed state.

    Use: ``c = s.trial``; run the world with ``c``; ``s.observe(V)``; repeat
    while not :attr:`done`.
    """

    def __init__(self, vw: VoltWatt) -> None:
        self.vw = vw
        self.c_max = vw.p_rated_kw
        self.c_min = vw.p_rated_kw * min(f for _, f in vw.curve.points)
        #: The trial to run next (kW; :data:`NO_CAP_KW` for none), or the committed cap once :attr:`done`.
        self.trial = NO_CAP_KW
        #: Power flows run so far.
        self.iterations = 0
        #: Whether :attr:`cap_kw` is committed (the last trial run).
        self.done = False
        #: The committed cap (kW, ``P_rated`` for "no cap binds"), and ``g - c`` at it.
        self.cap_kw = math.nan
        self.residual_kw = math.nan
        self._lo: tuple[float, float] | None = None  # (c, h) with h >= 0, once evaluated
        self._hi: tuple[float, float] | None = None  # (c, h) with h < 0
        self._lo_h = self._hi_h = math.nan  # Illinois' scaled end values
        self._side = ""
        self._width = math.inf
        self._final = False  # the last trial re-runs the bracket's lower end

    def observe(self, v_pu: float) -> None:
        """Takes the voltage of the trial :attr:`trial` and sets the next one (or :attr:`done`)."""
        if self.done:
            raise RuntimeError("the settled cap is already committed")
        self.iterations += 1
        c = min(self.trial, self.c_max)
        h = self.vw.cap_kw(v_pu) - c
        if self._final or abs(h) <= SETTLE_TOL_KW or (self.iterations == 1 and h >= 0.0):
            return self._commit(c, h)
        if self.iterations >= MAX_SETTLE_ITERATIONS:
            raise RuntimeError(
                f"the settled volt-watt cap did not close in {MAX_SETTLE_ITERATIONS} power flows "
                f"(bracket {self._lo} .. {self._hi} kW)"
            )
        if h > 0.0:
            self._lo, self._lo_h = (c, h), h
            if self._side == "lo":
                self._hi_h *= 0.5
            self._side = "lo"
        else:
            self._hi, self._hi_h = (c, h), h
            if self._side == "hi":
                self._lo_h *= 0.5
            self._side = "hi"
        lo_c = self._lo[0] if self._lo else self.c_min
        hi_c = self._hi[0] if self._hi else self.c_max
        width = hi_c - lo_c
        if width <= SETTLE_WIDTH_KW:
            # the curve jumps across the diagonal: commit the lower end, re-run if it is not this trial
            if self._lo is not None and self._lo[0] == c:
                return self._commit(c, h)
            return self._rerun(lo_c)
        if self.iterations == 1:
            x = max(min(h + c, hi_c), lo_c)  # the curve's cap at the uncapped voltage
        elif self._lo is not None and self._hi is not None and width <= 0.5 * self._width:
            x = lo_c + self._lo_h * width / (self._lo_h - self._hi_h)
        else:
            x = 0.5 * (lo_c + hi_c)
        if not (lo_c < x < hi_c or (x == lo_c and self._lo is None)):
            x = 0.5 * (lo_c + hi_c)  # (the bracket's lower end may be tried while unevaluated: g >= c there)
        self._width = width
        self.trial = x

    def _rerun(self, c: float) -> None:
        self._final = True
        self.trial = c

    def _commit(self, c: float, h: float) -> None:
        self.done = True
        self.trial = c
        self.cap_kw = c
        self.residual_kw = h


def rated_power_kw(start_value: Any, scalars: Mapping[str, Any]) -> float:
    """``P_rated`` of a configured turbine (METHOD.md 14): the largest
    ``P_gen`` over the speeds ``0 .. v_cap``, ``k1 min(v_r, v_cap)^3`` for
    METHOD.md 2's model (its ``P_gen`` does not depend on the height).

    ``start_value(name)`` gives a parameter's FMU default. A turbine with a
    ``power_table`` has another ``P_gen``: give ``p_rated_kw`` instead.
    """
    if scalars.get("power_table"):
        raise ConfigError("volt-watt with a power_table: give its rated power (p_rated_kw) explicitly")
    get = lambda name: float(scalars.get(name, start_value(name)))  # noqa: E731
    return get("k1") * min(get("v_r"), get("v_cap")) ** 3


def measures(rows: Sequence[Mapping[str, float]], step_s: float, knee_pu: float = IEEE1547_POINTS[0][0]) -> dict:
    """What the scenario reports of a run, from its per-step rows (keys
    ``turbine_net_kw``, ``curtailed_kw``, ``bus_vm_pu``): the exported net
    energy and the curtailed energy (kWh), the highest bus voltage (p.u.),
    the time (h) and steps the bus spent above ``knee_pu``, the
    voltage's excursion above it integrated over time (p.u. h), and the
    power flows run (all, and the most at one step: the settled loop's
    iterations, from ``settle_iterations`` where the rows have it)."""
    h = step_s / 3600.0
    above = sum(1 for r in rows if r["bus_vm_pu"] > knee_pu)
    # the settled loop's power flows (one a step otherwise)
    flows = [int(r.get("settle_iterations", 1)) for r in rows]
    # the voltage's excursion above the knee integrated over time (p.u. h)
    excess = sum(max(r["bus_vm_pu"] - knee_pu, 0.0) for r in rows) * h
    return {
        "exported_kwh": sum(r["turbine_net_kw"] for r in rows) * h,
        "curtailed_kwh": sum(r["curtailed_kw"] for r in rows) * h,
        "max_bus_vm_pu": max(r["bus_vm_pu"] for r in rows),
        "hours_above_knee": above * h,
        "steps_above_knee": above,
        "excess_pu_h": excess,
        "knee_pu": knee_pu,
        "power_flows": sum(flows),
        "max_iterations": max(flows),
    }


def plot_runs(runs: Mapping[str, Any], path: Path, knee_pu: float, start_h: float = 0.0, hours: float = 24.0) -> None:
    """The figure of the scenario's runs over ``hours`` from ``start_h``: bus voltage,
    the cap sent to the turbine, and the altitude flown. ``runs`` maps a
    label to a DataFrame with ``time_s``, ``bus_vm_pu``, ``export_limit_kw``
    and ``turbine_altitude_m``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for label, df in runs.items():
        d = df[(df["time_s"] >= start_h * 3600.0) & (df["time_s"] < (start_h + hours) * 3600.0)]
        t = d["time_s"] / 3600.0
        ls = "--" if "next-interval" in label else "-"  # the runs overlap where no cap binds
        ax[0].plot(t, d["bus_vm_pu"], ls=ls, label=label)
        cap = d["export_limit_kw"].where(d["export_limit_kw"] < NO_CAP_KW)
        ax[1].step(t, cap, where="post", ls=ls, label=label)
        ax[2].step(t, d["turbine_altitude_m"], where="post", ls=ls, label=label)
    ax[0].axhline(knee_pu, color="0.5", lw=0.8, ls="--")
    ax[0].set_ylabel("turbine bus\nvoltage (p.u.)")
    ax[1].set_ylabel("export limit\n(kW)")
    ax[2].set_ylabel("altitude (m)")
    ax[2].set_xlabel("hours since the start")
    ax[0].legend(loc="upper right", fontsize=8)
    fig.suptitle("Volt-watt curtailment (IEEE 1547-2018) of the AweTurbine on a weak feeder", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


#: The runs of the volt-watt scenario: mode -> (volt-watt planner, loop
#: timing). No volt-watt; volt-watt settled with the cap-blind and with the
#: cap-aware planner (the scenario's default timing); and the same two with
#: the next-interval timing (METHOD.md 14 as written).
SCENARIO_RUNS: dict[str, tuple[str, str]] = {
    "off": ("off", "settled"),
    "blind": ("blind", "settled"),
    "aware": ("aware", "settled"),
    "blind_next": ("blind", "next"),
    "aware_next": ("aware", "next"),
}
SCENARIO_MODES = tuple(SCENARIO_RUNS)

#: The figure's label of each run.
SCENARIO_LABELS = {
    "off": "no volt-watt",
    "blind": "settled volt-watt, cap-blind planner",
    "aware": "settled volt-watt, cap-aware planner",
    "blind_next": "next-interval volt-watt, cap-blind",
    "aware_next": "next-interval volt-watt, cap-aware",
}


def run_modes(run_one: Any, out: Path, step_s: float, knee_pu: float) -> dict:
    """The volt-watt scenario, for either world: ``run_one(mode, out_dir)``
    runs the world once (``mode`` one of :data:`SCENARIO_MODES`, see
    :data:`SCENARIO_RUNS`) and returns its per-step results as a DataFrame
    (columns ``time_s``, ``turbine_net_kw``, ``curtailed_kw``,
    ``bus_vm_pu``, ``export_limit_kw``, ``turbine_altitude_m``, and for a
    settled run ``settle_iterations``). Writes ``out/volt_watt.json`` (each
    run's :func:`measures`) and ``out/volt_watt.png`` (:func:`plot_runs`
    over the day of the highest voltage without volt-watt, or the whole
    run when shorter); returns the measures by mode."""
    import json

    out = Path(out)
    runs = {mode: run_one(mode, out / mode) for mode in SCENARIO_MODES}
    result = {mode: measures(df.to_dict("records"), step_s, knee_pu) for mode, df in runs.items()}
    for mode, m in result.items():
        m["volt_watt"], m["timing"] = SCENARIO_RUNS[mode]
    (out / "volt_watt.json").write_text(json.dumps(result, indent=2) + "\n")
    # the day of the highest voltage without volt-watt (or the whole run when shorter)
    off = runs["off"]
    end_h = float(off["time_s"].iloc[-1]) / 3600.0 + step_s / 3600.0
    peak_h = float(off["time_s"].iloc[int(off["bus_vm_pu"].to_numpy().argmax())]) / 3600.0
    start_h = min(24.0 * math.floor(peak_h / 24.0), max(0.0, end_h - 24.0))
    hours = min(24.0, end_h - start_h)
    plot_runs({SCENARIO_LABELS[m]: df for m, df in runs.items()}, out / "volt_watt.png", knee_pu, start_h, hours)
    return result


def print_modes(result: Mapping[str, Mapping[str, float]]) -> None:
    """The volt-watt scenario's table, one line per run."""
    print(
        f"{'run':<11} {'exported kWh':>13} {'curtailed kWh':>14} {'max V p.u.':>11} {'h above knee':>13} "
        f"{'power flows':>12}"
    )
    for mode, m in result.items():
        print(
            f"{mode:<11} {m['exported_kwh']:>13.3f} {m['curtailed_kwh']:>14.3f} {m['max_bus_vm_pu']:>11.5f} "
            f"{m['hours_above_knee']:>13.2f} {m['power_flows']:>12d}"
        )


def modes_main(prog: str, description: str, run: Any, default_out: str, step_type: type, argv: Any = None) -> int:
    """The command of a world's volt-watt scenario: the options of the
    example commands but ``--bus`` (:func:`~awe_grid.cli.add_run_options`,
    600 s steps; :func:`~awe_grid.cli.add_input_options`) and
    ``--record-start`` (0), then ``run(out=, hours=, step=, record=, fmu=,
    record_start=)`` and its table (:func:`print_modes`). A setting refused
    before anything started prints ``error: ...`` and exits with
    :data:`~awe_grid.cli.EXIT_CONFIG`, as the example commands do."""
    import argparse
    import sys

    from .cli import EXIT_CONFIG, add_input_options, add_run_options

    ap = argparse.ArgumentParser(prog=prog, description=description)
    # The weak feeder fixes the turbine's bus: no --bus.
    add_run_options(ap, default_out, step_type, step_type(600), "communication step, s", bus=False)
    add_input_options(ap)
    ap.add_argument("--record-start", type=int, default=0, help="first record interval [0]")
    a = ap.parse_args(argv)
    try:
        record, fmu = (Path(x) if x else None for x in (a.record, a.fmu))
        result = run(out=a.out, hours=a.hours, step=a.step, record=record, fmu=fmu, record_start=a.record_start)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_CONFIG
    print_modes(result)
    print(f"wrote {Path(a.out) / 'volt_watt.json'}, {Path(a.out) / 'volt_watt.png'}")
    return 0
