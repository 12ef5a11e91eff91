"""Writes the two example power tables of METHOD.md section 12.

    python3 examples/power/tables.py [--check]

`paper.csv`: the paper's buoyant turbine, `P_gen(v) = k1 min(v_r, v)^3`
(section 2's defaults, k1 = 0.0579 kW s^3/m^3, v_r = 12 m/s), sampled every
0.05 m/s from 0 to v_r and once at 40 m/s: 242 rows, inside the 256-row limit.
Above v_r the power is flat, so the two end rows are exact and the
interpolation error lives in [0, v_r]: linear interpolation of `k1 v^3` with
step `d` errs by at most `k1 * 6 v_r * d^2 / 8` = 0.0013 kW, within section
12's 0.02 kW.

`kite.csv`: a soft-wing pumping kite, mean cycle power by wind speed at the
operating altitude (rows) and by that altitude (columns), from the
quasi-steady traction model of Schmehl, Noom and van der Vlugt (2013), with
the effective tether drag and the force and power limits of the quasi-steady
pumping model of van der Vlugt, Bley, Noom and Schmehl (2019). Every
assumption is a constant below; `docs/guide/power.md` discusses them.

`--check` writes nothing and exits 1 when a committed table differs from what
this script computes (the test suite runs it).

Only the standard library: the tables are text any tool can read.
"""

import argparse
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

# --- the paper's turbine (METHOD.md section 2 defaults) ---------------------
K1 = 0.0579  # kW s^3/m^3
V_R = 12.0  # m/s
PAPER_STEP = 0.05  # m/s
PAPER_TOP = 40.0  # m/s, the last row; the power is flat above v_r

# --- the pumping kite ---------------------------------------------------------
WING_AREA = 60.0  # m^2, projected area of a soft wing of the 100 kW class
C_L = 0.9  # lift coefficient during reel-out (powered)
C_D_KITE = 0.15  # drag coefficient of wing and control unit: L/D = 6
TETHER_DIAMETER = 0.014  # m, an ultra-high-molecular-weight polyethylene line
C_D_TETHER = 1.1  # drag coefficient of a cylinder in cross flow
ELEVATION = math.radians(30.0)  # tether elevation during reel-out, fixed
# The kite flies at the operating altitude h with a straight tether of length
# h / sin(elevation): a higher altitude means a longer tether and more drag.
F_MAX = 60_000.0  # N, tether force limit (depowering above it)
P_REEL_OUT_MAX = 200.0  # kW, generator limit during reel-out
CYCLE_EFFICIENCY = 0.6  # mean cycle power / reel-out power (retraction, turns)
V_CUT_IN = 4.0  # m/s, below it the kite stays landed (no power, no cost)
V_CUT_OUT = 25.0  # m/s, at and above it the kite is landed
KITE_HEIGHTS = list(range(150, 1001, 50))  # m above ground: the default gates
KITE_STEP = 0.25  # m/s
AIR_DENSITY_0 = 1.225  # kg/m^3 at sea level (ISA); the site is at sea level


def air_density(h: float) -> float:
    """ISA troposphere density (kg/m^3) at height h (m)."""
    return AIR_DENSITY_0 * (1.0 - 2.25577e-5 * h) ** 4.25588


def reel_out_power(v: float, h: float) -> float:
    """Reel-out power (kW) of the massless-kite quasi-steady model.

    With crosswind flight at glide ratio `g = C_L / C_D` (the drag including
    the tether's), the tether force is
    `F = q A C_R (1 + g^2) (cos(elevation) - f)^2` with `q = rho v^2 / 2`,
    `C_R = sqrt(C_L^2 + C_D^2)` and reel-out factor `f = v_reel / v`; the power
    `F f v` is largest at `f = cos(elevation) / 3`. Above the force limit the
    kite is depowered by reeling out faster (`F = F_MAX`), and the generator
    caps the power.
    """
    tether = h / math.sin(ELEVATION)
    c_d = C_D_KITE + 0.25 * C_D_TETHER * TETHER_DIAMETER * tether / WING_AREA
    c_r = math.hypot(C_L, c_d)
    glide = C_L / c_d
    q = 0.5 * air_density(h) * v * v
    force_per_gap2 = q * WING_AREA * c_r * (1.0 + glide * glide)  # N per (cos - f)^2
    cos_e = math.cos(ELEVATION)
    f = cos_e / 3.0
    force = force_per_gap2 * (cos_e - f) ** 2
    if force > F_MAX:
        f = cos_e - math.sqrt(F_MAX / force_per_gap2)
        force = F_MAX
    return min(force * f * v / 1000.0, P_REEL_OUT_MAX)


def kite_power(v: float, h: float) -> float:
    """Mean cycle power (kW) at wind speed v (m/s) at altitude h (m)."""
    if v < V_CUT_IN or v >= V_CUT_OUT:
        return 0.0
    return CYCLE_EFFICIENCY * reel_out_power(v, h)


def paper_table() -> str:
    n = round(V_R / PAPER_STEP)
    # rounded, so that the row's text is the speed its power was computed at
    speeds = [round(i * PAPER_STEP, 2) for i in range(n + 1)] + [PAPER_TOP]
    # one column: no height dependence (its height is immaterial)
    lines = ["v_m_s,500"]
    for v in speeds:
        # repr: the shortest text that reads back as the same double
        lines.append(f"{v!r},{K1 * min(V_R, v) ** 3!r}")
    return "\n".join(lines) + "\n"


def kite_table() -> str:
    # up to just below cut-out, then the cut-out row of zeros and one above
    # (METHOD.md 12's convention for a table that cuts out)
    n = round(V_CUT_OUT / KITE_STEP)
    speeds = [i * KITE_STEP for i in range(n)] + [V_CUT_OUT, 40.0]
    lines = ["v_m_s," + ",".join(str(h) for h in KITE_HEIGHTS)]
    for v in speeds:
        row = [f"{kite_power(v, h):.3f}" for h in KITE_HEIGHTS]
        lines.append(f"{v:g}," + ",".join(row))
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compare with the committed tables; write nothing")
    args = ap.parse_args()
    stale = []
    for name, text in (("paper.csv", paper_table()), ("kite.csv", kite_table())):
        path = HERE / name
        if args.check:
            if not path.exists() or path.read_text(encoding="utf-8") != text:
                stale.append(name)
        else:
            path.write_text(text, encoding="utf-8")
            print(f"wrote {path} ({text.count(chr(10)) - 1} speeds)")
    if stale:
        print(f"stale: {', '.join(stale)} (run python3 examples/power/tables.py)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
