#!/usr/bin/env python3
"""Converts a Scintec MFAS sodar file (format MND, `FORMAT-1`) into the
wind record's wide CSV: one row per averaging period, one column per chosen
height, the horizontal wind speed in m/s, an empty field where the sodar
reports its missing value.

The row's time is the start of the averaging period (the file stamps each
profile with the period's end and its length), written as UTC: the file
names no time zone. Only the standard library is
used, so the vendored fixture can be rebuilt anywhere:

    python3 scripts/mfas_sodar_csv.py sodar.20230404.mnd > planner/tests/fixtures/sodar_20230404.csv

(planner/tests/fixtures/README.md names the original and its SHA-256.)
"""

import argparse
import datetime as dt
import hashlib
import re
import sys

# A profile's header: `YYYY-MM-DD HH:MM:SS HH:MM:SS` (end of the period, its length).
PROFILE = re.compile(r"^(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d) (\d\d):(\d\d):(\d\d)$")


def speed_definition(lines):
    """The speed variable's column symbol and missing value, from the
    file's `# variable definitions` (e.g. `wind speed # speed # m/s # G1 # 0 # 99.99`)."""
    for line in lines:
        fields = [f.strip() for f in line.split("#")]
        if len(fields) == 6 and fields[0] == "wind speed":
            return fields[1], fields[5]
    sys.exit("no `wind speed` variable definition in the file")


def profiles(lines, symbol):
    """(start time, {height m: speed text}) per profile, in file order."""
    out = []
    current = None
    column = None
    for number, line in enumerate(lines, start=1):
        m = PROFILE.match(line)
        if m:
            end = dt.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S")
            length = dt.timedelta(hours=int(m.group(2)), minutes=int(m.group(3)), seconds=int(m.group(4)))
            current = {}
            out.append((end - length, current))
            continue
        if current is None or not line.strip():
            continue
        if line.startswith("#"):
            names = line[1:].split()
            if "z" in names and symbol in names:
                column = (names.index("z"), names.index(symbol))
            continue
        if column is None:
            sys.exit(f"line {number}: a data row before its column header")
        fields = line.split()
        current[int(fields[column[0]])] = fields[column[1]]
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("mnd", help="the MFAS sodar file")
    p.add_argument("--heights", default="150:500:50", help="start:stop:step in m (inclusive) [150:500:50]")
    args = p.parse_args()
    start, stop, step = (int(x) for x in args.heights.split(":"))
    heights = list(range(start, stop + 1, step))
    data = open(args.mnd, "rb").read()
    lines = data.decode("latin-1").splitlines()
    symbol, missing = speed_definition(lines)
    rows = profiles(lines, symbol)
    w = sys.stdout.write
    w(f"# Scintec MFAS sodar, {args.mnd.rsplit('/', 1)[-1]} (SHA-256 {hashlib.sha256(data).hexdigest()}),\n")
    w(f"# horizontal wind speed (m/s) at {start}-{stop} m every {step} m; empty: the sodar's missing value;\n")
    w("# time: the start of each averaging period, as stamped (no time zone given; written as UTC).\n")
    w("# Made by scripts/mfas_sodar_csv.py.\n")
    w("time," + ",".join(str(h) for h in heights) + "\n")
    for t, speeds in rows:
        cells = []
        for h in heights:
            if h not in speeds:
                sys.exit(f"{t}: no row for height {h} m")
            v = speeds[h]
            cells.append("" if float(v) == float(missing) else v)
        w(t.strftime("%Y-%m-%dT%H:%M:%SZ") + "," + ",".join(cells) + "\n")


if __name__ == "__main__":
    main()
