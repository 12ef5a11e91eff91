"""``python -m awe``: the ``awe`` program, as the console script runs it."""

import sys

from ._cli import main

sys.exit(main())
