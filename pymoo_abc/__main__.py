"""``python -m pymoo_abc``: the ``pymoo-abc`` command."""

import sys

from pymoo_abc.cli import main

if __name__ == "__main__":
    sys.exit(main())
