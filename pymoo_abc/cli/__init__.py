"""The ``pymoo-abc`` command: ``solve``, ``bench``, ``summary``, ``reproduce`` and ``list``.

Run ``pymoo-abc --help`` (or ``python -m pymoo_abc --help``). :func:`main` is the entry point;
it returns the exit status instead of exiting so that it can be called in-process.
User errors (unknown names, bad paths, malformed arena files) print one line on stderr and give
exit status 2. The parser is in :mod:`pymoo_abc.cli.parser`, each command's options in
:mod:`pymoo_abc.cli.options`.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from .errors import CliError
from .parser import build_parser

__all__ = ["main", "build_parser", "CliError"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``pymoo-abc`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 success, 1 a run failed (or was lost), 2 a usage error (one line on
        stderr), 130 interrupted (Ctrl-C).
    """
    parser = build_parser()
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:  # argparse: --help or --version (0) or a usage error (2)
        return int(exc.code or 0)
    try:
        return args.func(args)
    except CliError as exc:
        print(f"pymoo-abc: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pymoo-abc: interrupted", file=sys.stderr)
        return 130
