"""AMOABC: the Adaptive Multi-Objective Artificial Bee Colony for pymoo.

The public names are imported on first use, so that ``pymoo-abc`` starts (and answers Ctrl-C)
before pymoo is loaded.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = [
    "AMOABC",
    "RULES",
    "AMOABC1Phi",
    "AMOABC2Phi",
    "AMOABC3Phi",
    "CallablePhi",
    "ClassicPhi",
    "PhiRule",
]

_HOME = {"AMOABC": "pymoo_abc.algorithm"} | {name: "pymoo_abc.phi" for name in __all__[1:]}


def __getattr__(name: str) -> Any:
    if name not in _HOME:
        raise AttributeError(f"module 'pymoo_abc' has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOME[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
