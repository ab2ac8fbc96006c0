"""AMOABC: the Adaptive Multi-Objective Artificial Bee Colony for pymoo."""

from pymoo_abc.algorithm import AMOABC
from pymoo_abc.phi import (
    RULES,
    AMOABC1Phi,
    AMOABC2Phi,
    AMOABC3Phi,
    CallablePhi,
    ClassicPhi,
    PhiRule,
)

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
