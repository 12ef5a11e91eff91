"""The real sodar day among the test fixtures (planner/tests/fixtures/,
README there): scripts/mfas_sodar_csv.py converts a Scintec MFAS file as
the README says, checked on a small file written here by hand, and the
committed CSV carries the original's SHA-256 that the README names."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "mfas_sodar_csv.py"
FIXTURES = ROOT / "planner" / "tests" / "fixtures"

# Two profiles in the MND layout: the file header, the variable
# definitions (speed's missing value 99.99), then each profile's stamp (end
# of the period, its length), a column header and one row per height, the
# heights from the top down as the sodar writes them.
MND = """FORMAT-1
2023-04-04 00:15:00 0
MFAS
6 26 3

#
# variable definitions
#
height # z # m # Z1 # 0 # 99999
wind speed # speed # m/s # G1 # 0 # 99.99
wind direction # dir # deg # R1 # 0 # 999.9
#
# beginning of data block
#

2023-04-04 00:15:00 00:15:00
#    z  speed    dir
   250   7.50  200.0
   200   6.25  201.0
   150  99.99  202.0

2023-04-04 00:30:00 00:15:00
#    z  speed    dir
   250   8.00  203.0
   200   7.75  204.0
   150   5.00  999.9
"""


def convert(path, *args):
    return subprocess.run(
        [sys.executable, str(SCRIPT), str(path), *args], capture_output=True, text=True, timeout=60
    )


def test_the_converter_writes_the_wide_csv_the_readme_describes(tmp_path):
    mnd = tmp_path / "sodar.20230404.mnd"
    mnd.write_text(MND, encoding="latin-1")
    done = convert(mnd, "--heights", "150:250:50")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    comments = [l for l in lines if l.startswith("#")]
    assert "sodar.20230404.mnd" in comments[0]
    # The header, then each period's start (the stamp less 15 min) with the
    # speeds by height, the missing value as an empty field.
    assert [l for l in lines if not l.startswith("#")] == [
        "time,150,200,250",
        "2023-04-04T00:00:00Z,,6.25,7.50",
        "2023-04-04T00:15:00Z,5.00,7.75,8.00",
    ]
    # A height the file does not have is refused, naming it.
    done = convert(mnd, "--heights", "150:300:50")
    assert done.returncode != 0 and "300 m" in done.stderr


def test_the_committed_csv_names_the_original_the_readme_names():
    csv = (FIXTURES / "sodar_20230404.csv").read_text()
    readme = (FIXTURES / "README.md").read_text()
    digest = re.search(r"SHA-256 ([0-9a-f]{64})", csv).group(1)
    assert digest in readme
    assert "scripts/mfas_sodar_csv.py" in readme and "sodar.20230404.mnd" in csv
