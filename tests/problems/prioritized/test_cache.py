"""Tests for problems/prioritized/cache.py: the last few plans."""

from problems.prioritized import cache


def test_cache_keeps_the_most_recently_used_plans(monkeypatch):
    monkeypatch.setattr(cache, "_PLANS", type(cache._PLANS)())
    made = []

    def make(key):
        return lambda: made.append(key) or f"plan {key}"

    for key in range(cache.PLANS_KEPT):
        assert cache.cached_plan(key, make(key)) == f"plan {key}"
    assert cache.cached_plan(0, make(0)) == "plan 0"  # stored: 0 is now the most recent
    cache.cached_plan("new", make("new"))  # drops the least recently used: 1
    assert made == [*range(cache.PLANS_KEPT), "new"]
    cache.cached_plan(0, make(0))
    cache.cached_plan(1, make(1))
    assert made[-1] == 1 and made.count(0) == 1
    cache.clear_plans()
    assert not cache._PLANS
