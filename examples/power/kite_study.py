"""The study with the pumping kite of `kite.csv` beside the paper's turbine,
on the same record: how the sensors' worth and the paper's findings change
when the airborne system changes.

    python3 examples/power/kite_study.py [--awe target/release/awe]
        [--record FILE] [--out out/kite_study] [--threads N]

Runs `awe study` twice: the paper's model (METHOD.md section 2) and the kite
(section 12's table model, `--power-table examples/power/kite.csv`) with
`k2 = 0`, because the kite's mean cycle power already pays for staying
aloft; `k3`, the cost of moving, keeps its default (reeling the tether in and
out to change altitude costs energy too). Each study writes its own folder
under `--out` (study.json, study.csv, figures, report.html); the script
prints a Markdown table of the two side by side on stdout.

Only the standard library and the `awe` program.
"""

import argparse
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
SENSORS = ("single", "multiple", "remote")

#: The two systems: a name, and the flags that select it.
SYSTEMS = (
    ("paper turbine", []),
    ("pumping kite", ["--power-table", str(HERE / "kite.csv"), "--k2", "0"]),
)


def run_study(awe: str, flags: list, out: Path, record: str | None, threads: int | None) -> dict:
    cmd = [awe, "study", "--out", str(out), *flags]
    if record:
        cmd += ["--record", record]
    if threads:
        cmd += ["--threads", str(threads)]
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
    with open(out / "study.json", encoding="utf-8") as f:
        return json.load(f)


def best_per_sensor(report: dict) -> dict:
    """sensor -> its best scenario (largest mean net power; the study's rule)."""
    best = {}
    for s in report["scenarios"]:
        b = best.get(s["sensor"])
        if b is None or s["mean_power_kw"] > b["mean_power_kw"]:
            best[s["sensor"]] = s
    return best


def strategy(s: dict) -> str:
    name = {"expected_energy": "EE", "ucb": "UCB", "probability_of_improvement": "PI"}[s["objective"]]
    return f"{name} {s['alpha']:.2f}" if s.get("alpha") is not None else name


def ratio(x) -> str:
    return "n/a" if x is None else f"{x:.3f}"


def table(reports: list) -> str:
    """The Markdown comparison of the systems' studies."""
    names = [name for name, _ in SYSTEMS]
    lines = ["| | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]

    def row(label, cells):
        lines.append(f"| {label} | " + " | ".join(cells) + " |")

    omni = [r["baselines"]["omniscient"] for r in reports]
    row("omniscient, mean net kW", [f"{o['mean_power_kw']:.1f}" for o in omni])
    fixed = [r["baselines"]["fixed_best"] for r in reports]
    row(
        "best fixed altitude: kW (ratio)",
        [f"{f['altitude_m']:.0f} m: {f['mean_power_kw']:.1f} ({ratio(f['ratio'])})" for f in fixed],
    )
    bests = [best_per_sensor(r) for r in reports]
    for sensor in SENSORS:
        row(
            f"{sensor}, best: kW (ratio)",
            [f"{strategy(b[sensor])}: {b[sensor]['mean_power_kw']:.1f} ({ratio(b[sensor]['ratio'])})" for b in bests],
        )
    for i, finding in enumerate(reports[0]["findings"]):
        cells = []
        for r in reports:
            f = r["findings"][i]
            value = f.get("value")
            cells.append(f"{f['verdict']} ({value:.3g})" if isinstance(value, (int, float)) else f["verdict"])
        row(f"*{finding['claim']}*", cells)
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--awe", default=str(ROOT / "target" / "release" / "awe"), help="the awe program")
    ap.add_argument("--record", help="a wind record (default: the embedded default record)")
    ap.add_argument("--out", default="out/kite_study", help="folder for the two studies' outputs")
    ap.add_argument("--threads", type=int, help="threads per study (awe study --threads)")
    args = ap.parse_args()
    out = Path(args.out)
    reports = []
    for name, flags in SYSTEMS:
        folder = out / name.replace(" ", "_")
        print(f"{name}: awe study -> {folder}", file=sys.stderr)
        reports.append(run_study(args.awe, flags, folder, args.record, args.threads))
    print(table(reports))
    return 0


if __name__ == "__main__":
    sys.exit(main())
