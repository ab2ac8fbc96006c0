"""A plain ``pytest`` tests the working tree, not an installed copy of the packages."""

import subprocess
import sys
from pathlib import Path

import problems
import pymoo_abc

ROOT = Path(__file__).resolve().parents[1]


def test_packages_come_from_the_working_tree():
    for package in (pymoo_abc, problems):
        where = Path(package.__file__).resolve()
        assert where.is_relative_to(ROOT), f"{package.__name__} imported from {where}"
        assert where.parent.name == package.__name__


def test_subprocesses_import_the_working_tree(tmp_path):
    code = "import problems, pymoo_abc; print(pymoo_abc.__file__); print(problems.__file__)"
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    for line in out.stdout.split():
        assert Path(line).resolve().is_relative_to(ROOT), line
