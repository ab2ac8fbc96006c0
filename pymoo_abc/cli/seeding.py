"""The command's detour seeding now lives in :mod:`problems.detour`; these names remain."""

from problems.detour import DetourSampling, detour_candidates, meetings

__all__ = ["DetourSampling", "detour_candidates", "meetings"]
