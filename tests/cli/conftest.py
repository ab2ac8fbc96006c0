"""Shared helpers for the command's tests."""

from __future__ import annotations

import pytest


@pytest.fixture
def run_cli(capsys):
    """Run ``pymoo-abc`` in-process: returns ``(status, stdout, stderr)``."""
    from pymoo_abc.cli import main

    def run(*argv: str):
        status = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return status, out, err

    return run
