"""AMOABC: the Adaptive Multi-Objective Artificial Bee Colony for pymoo."""
