"""Session setup for every test directory: subprocesses test the working tree too.

pyproject's ``pythonpath = ["."]`` puts the repository first on this process's ``sys.path``;
a test that starts ``python -m pymoo_abc`` or ``python -c ...`` gets the same through
``PYTHONPATH``, so it cannot run a stale installed copy either (tests/test_layout.py).
"""

import os
from pathlib import Path

ROOT = str(Path(__file__).resolve().parents[1])

_old = os.environ.get("PYTHONPATH")
if not _old or _old.split(os.pathsep)[0] != ROOT:
    os.environ["PYTHONPATH"] = ROOT if not _old else ROOT + os.pathsep + _old
