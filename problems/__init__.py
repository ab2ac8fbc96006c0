"""Multi-robot path-planning problems for pymoo."""
