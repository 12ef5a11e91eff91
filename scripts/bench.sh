#!/usr/bin/env bash
# The whole-study benchmark: wall time, CPU time and peak resident memory
# (GNU time's "Maximum resident set size") of `awe study` on the default
# record (3 threads, 1 thread, bootstrap on) and on records of 2e5 and 1e6
# intervals x 4 gates (the largest the record limits allow), written into a
# temporary folder that is removed at the end.
#
#   scripts/bench.sh [AWE_BINARY] [--quick]
#
# --quick leaves out the 1e6-interval record (about a minute per study).
# The criterion benches of the stages are `cargo bench -p awe-planner`.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
AWE="${1:-$ROOT/target/release/awe}"
QUICK="${2:-}"
[ -x "$AWE" ] || { echo "no awe binary at $AWE (cargo build --release -p awe-cli)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "GNU time (/usr/bin/time) is needed" >&2; exit 2; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

# A synthetic record of N intervals (30 min) at the 4 gates 150-600 m:
# smooth diurnal and synoptic cycles plus a deterministic ripple.
record() {
  python3 - "$1" "$2" <<'PY'
import math, sys
n, path = int(sys.argv[1]), sys.argv[2]
with open(path, "w") as f:
    f.write("time,150,300,450,600\n")
    for k in range(n):
        t = k * 1800
        base = 8 + 3 * math.sin(2 * math.pi * k / 48) + 2 * math.sin(2 * math.pi * k / 331)
        row = [max(0.0, base + 0.8 * g + 0.7 * math.sin(k * 0.37 + g * 1.3)) for g in range(4)]
        f.write(f"{t}," + ",".join(f"{v:.2f}" for v in row) + "\n")
PY
}

measure() { # label, then the awe arguments
  local label="$1"; shift
  /usr/bin/time -f "%e %U %M" -o "$TMP/time" "$AWE" study --out "$TMP/out" "$@" >/dev/null 2>"$TMP/err" \
    || { cat "$TMP/err" >&2; exit 1; }
  read -r wall user rss <"$TMP/time"
  printf '| %s | %s s | %s s | %s MiB |\n' "$label" "$wall" "$user" "$((rss / 1024))"
}

echo "| awe study | wall | CPU (user) | peak RSS |"
echo "|---|---:|---:|---:|"
measure "default record, 3 threads" --threads 3
measure "default record, 1 thread" --threads 1
record 200000 "$TMP/r2e5.csv"
measure "2e5 intervals x 4 gates, 3 threads" --record "$TMP/r2e5.csv" --h-max 600
if [ "$QUICK" != "--quick" ]; then
  record 1000000 "$TMP/r1e6.csv"
  measure "1e6 intervals x 4 gates, 3 threads" --record "$TMP/r1e6.csv" --h-max 600
fi
