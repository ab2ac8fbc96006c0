#!/usr/bin/env bash
# Build the documentation (HTML) with warnings as errors; run from anywhere.
# Needs the docs extra: pip install ".[docs]". Output: docs/_build/html/index.html
set -euo pipefail
cd "$(dirname "$0")/.."
exec sphinx-build -W --keep-going -b html docs docs/_build/html "$@"
