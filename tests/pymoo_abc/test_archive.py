"""External archive invariants (hypothesis): feasible, non-dominated, duplicate-free, bounded."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from pymoo.core.population import Population
from pymoo.indicators.hv import HV
from pymoo.util.dominator import Dominator

from pymoo_abc.archive import (
    HV_REFERENCE,
    ParetoArchive,
    _weakly_dominates,
    crowding_label,
    hv_prune,
    select_archive,
    truncate,
    update_archive,
)


def dominated_rows(F):
    le = np.all(F[:, None, :] <= F[None, :, :], axis=2)
    lt = np.any(F[:, None, :] < F[None, :, :], axis=2)
    return np.any(le & lt, axis=0)  # row j dominated by some row i


@st.composite
def pools(draw):
    n = draw(st.integers(1, 60))
    m = draw(st.integers(2, 4))
    # small integer grid: many ties, duplicates and shared maxima
    F = draw(arrays(np.float64, (n, m), elements=st.integers(0, 6).map(float)))
    CV = draw(arrays(np.float64, (n,), elements=st.sampled_from([0.0, 0.0, 0.0, 0.5, 2.0])))
    size = draw(st.integers(1, 12))
    return F, CV, size


@settings(max_examples=80, deadline=None)
@given(pools())
def test_select_archive_invariants(pool):
    F, CV, size = pool
    keep = select_archive(F, CV, size)
    assert len(keep) == len(np.unique(keep))
    if not np.any(CV <= 0):
        assert len(keep) == 1 and CV[keep[0]] == CV.min()
        return
    K = F[keep]
    assert np.all(CV[keep] <= 0)
    assert 1 <= len(K) <= size
    assert len(np.unique(K, axis=0)) == len(K)
    assert not dominated_rows(K).any()
    # nothing feasible outside dominates an archived point
    feas = F[CV <= 0]
    assert not np.any(
        np.all(feas[:, None] <= K[None], axis=2) & np.any(feas[:, None] < K[None], axis=2)
    )
    # the front is kept whole when it fits
    n_front = len(np.unique(feas[~dominated_rows(feas)], axis=0))
    assert len(K) == min(size, n_front)


@settings(max_examples=40, deadline=None)
@given(pools(), st.integers(1, 5))
def test_incremental_archive_matches_invariants(pool, n_batches):
    F, CV, size = pool
    arch = ParetoArchive(size)
    for rows in np.array_split(np.arange(len(F)), n_batches):
        batch = Population.new(X=F[rows], F=F[rows], G=CV[rows, None])
        arch.add(batch)
        assert len(arch) <= size and len(arch) == len(arch.F) == len(arch.X)
    if arch.feasible:
        assert not dominated_rows(arch.F).any()
        assert len(np.unique(arch.F, axis=0)) == len(arch.F)
        assert np.array_equal(arch.pop.get("F"), arch.F)


@settings(max_examples=60, deadline=None)
@given(pools(), st.integers(1, 20))
def test_weak_dominance_is_pymoos_dominance_plus_equality(pool, n_other):
    F = pool[0]
    Q = F[::-1][:n_other]  # rows shared with F, so ties and duplicates across the two
    le = _weakly_dominates(F, Q)
    M = Dominator.calc_domination_matrix(F, Q)  # 1: F[i] dominates Q[j]; -1: the reverse
    equal = (F[:, None, :] == Q[None, :, :]).all(axis=2)
    ge = _weakly_dominates(Q, F).T
    assert np.array_equal(le & ~equal, M == 1)
    assert np.array_equal(ge & ~equal, M == -1)
    assert np.array_equal(le & ge, equal)
    assert np.array_equal(_weakly_dominates(F), _weakly_dominates(F, F))


def test_truncation_keeps_extremes_and_spreads():
    t = np.linspace(0, 1, 201)
    F = np.column_stack([t, 1 - np.sqrt(t)])
    keep = truncate(F, 20)
    assert len(keep) == 20 and {0, 200} <= set(keep.tolist())
    gaps = np.diff(np.sort(t[keep]))
    assert gaps.max() < 5 * gaps.mean()


def test_ties_on_an_objective_maximum_do_not_crash():
    # three objectives, several points share the maximum (and minimum) of objective 3
    F = np.array(
        [[0, 5, 3], [1, 4, 3], [2, 3, 3], [3, 2, 3], [4, 1, 3], [5, 0, 3], [2, 2, 0], [1, 1, 3.0]]
    )
    F = F[~dominated_rows(F)]
    for label in (None, "hv", "crowding", "pcd", "mnn", "2nn", "cd"):
        keep = truncate(F, 3, label)
        assert len(keep) == 3
    # a constant objective is ignored rather than divided by zero
    G = np.column_stack([np.linspace(0, 1, 9), np.linspace(1, 0, 9), np.full(9, 2.0)])
    assert len(truncate(G, 4)) == 4


def test_default_pruning_is_hv_up_to_three_objectives():
    assert [crowding_label(m) for m in (2, 3, 4, 5)] == ["hv", "hv", "2nn", "2nn"]


def _front(n, m, seed):
    """``n`` random points on the positive unit sphere (mutually non-dominated, distinct)."""
    F = np.abs(np.random.default_rng(seed).normal(size=(n, m))) + 1e-3
    return F / np.linalg.norm(F, axis=1, keepdims=True)


@pytest.mark.parametrize("m", [2, 3])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_hv_prune_removes_the_least_contributor_each_time(m, seed):
    # reference: the contributions as differences of pymoo's HV, recomputed after each removal
    F = _front(14, m, seed)
    Fn = (F - F.min(axis=0)) / (F.max(axis=0) - F.min(axis=0))
    hv = HV(ref_point=np.full(m, HV_REFERENCE))
    alive = list(range(len(Fn)))
    ends = set(np.argmin(Fn, axis=0).tolist())
    while len(alive) > 6:
        total = hv(Fn[alive])
        loss = {i: total - hv(Fn[[j for j in alive if j != i]]) for i in alive if i not in ends}
        alive.remove(min(loss, key=loss.get))
    assert hv_prune(Fn, 6).tolist() == sorted(alive)


def _plane_front(n, seed):
    """Distinct points of the integer plane ``x + y + z = 12``: many equal contributions."""
    grid = np.array([(x, y, 12 - x - y) for x in range(13) for y in range(13 - x)], dtype=float)
    rows = np.random.default_rng(seed).permutation(len(grid))[:n]
    return grid[rows] / 12.0


def _hv_prune_reference(Fn, n_keep):
    """The straightforward loop: moocore's public ``hv_contributions`` of the survivors."""
    from moocore import hv_contributions

    protected = np.zeros(len(Fn), dtype=bool)
    protected[np.argmin(Fn, axis=0)] = True
    alive = np.arange(len(Fn))
    while len(alive) > n_keep:
        c = hv_contributions(Fn[alive], ref=np.full(Fn.shape[1], HV_REFERENCE))
        c[protected[alive]] = np.inf
        alive = np.delete(alive, int(np.argmin(c)))
    return alive


@pytest.mark.parametrize("seed", range(6))
def test_contribution_kernel_gives_moocores_values(seed):
    from moocore import hv_contributions

    from pymoo_abc.archive import _ContributionKernel

    F = _plane_front(40, seed) if seed % 2 else _front(40, 3, seed)
    points = F.copy()
    kernel = _ContributionKernel(points, HV_REFERENCE)
    for m in (40, 17, 3, 1):
        want = hv_contributions(points[:m], ref=np.full(3, HV_REFERENCE))
        assert np.array_equal(kernel(m), want)
        kernel(m)[:] = -1.0  # a caller may write into the view: the next call starts afresh
    points[:5] = points[5:10]  # the buffer's rows may change between calls
    want = hv_contributions(points[:20], ref=np.full(3, HV_REFERENCE))
    assert np.array_equal(kernel(20), want)
    kernel._call = None  # the fallback (moocore's private module unusable): the same values
    assert np.array_equal(kernel(20), want)


def test_moocore_library_is_used_directly_only_on_checked_versions():
    import moocore

    from pymoo_abc.archive import MOOCORE_DIRECT, _moocore_library, _version

    # the versions where the C signature was checked use it (the probe agrees); others never
    # call it, since a C call with another signature could write past its buffers
    assert (_moocore_library() is not None) == (_version(moocore.__version__) in MOOCORE_DIRECT)
    assert _version("0.3.2") == (0, 3) and _version("0.1.10") == (0, 1) and _version("x.y") == ()


@pytest.mark.parametrize("seed", range(8))
def test_hv_prune_3d_equals_the_straightforward_loop(seed):
    # ties (equal contributions on the plane) are broken by the first survivor, as argmin does
    F = _plane_front(60, seed) if seed % 2 else _front(60, 3, seed)
    Fn = (F - F.min(axis=0)) / (F.max(axis=0) - F.min(axis=0))
    for n_keep in (3, 20, 59, 60):
        assert np.array_equal(hv_prune(Fn, n_keep), _hv_prune_reference(Fn, n_keep))


@pytest.mark.parametrize("m", [2, 3])
def test_hv_pruning_keeps_more_hypervolume_than_crowding(m):
    F = _front(150, m, 7)
    Fn = (F - F.min(axis=0)) / (F.max(axis=0) - F.min(axis=0))
    hv = HV(ref_point=np.full(m, HV_REFERENCE))
    by_hv = truncate(F, 40, "hv")
    assert set(np.argmin(F, axis=0).tolist()) <= set(by_hv.tolist())
    assert hv(Fn[by_hv]) > hv(Fn[truncate(F, 40, "pcd" if m == 2 else "2nn")])


def test_least_infeasible_fallback_and_recovery():
    pop = Population.new(X=np.zeros((3, 1)), F=np.ones((3, 2)), G=np.array([[3.0], [1.0], [2.0]]))
    arch = update_archive(None, pop, 10)
    assert len(arch) == 1 and arch[0].CV[0] == 1.0
    feas = Population.new(X=np.ones((1, 1)), F=np.full((1, 2), 9.0), G=np.array([[-1.0]]))
    arch = update_archive(arch, feas, 10)
    assert len(arch) == 1 and arch[0].F[0] == 9.0


@pytest.mark.parametrize("n_obj", [1, 2, 3])
def test_update_archive_any_n_obj(n_obj):
    rng = np.random.default_rng(n_obj)
    F = rng.random((80, n_obj))
    pop = Population.new(X=F.copy(), F=F)
    arch = update_archive(None, pop, 10)
    assert 1 <= len(arch) <= 10
    if n_obj == 1:
        assert len(arch) == 1 and arch[0].F[0] == F.min()


@settings(max_examples=40, deadline=None)
@given(pools(), st.integers(1, 5))
def test_incremental_archive_equals_sorting_the_pool(pool, n_batches):
    # without truncation, merging batch by batch gives the pool's archive (older copies first)
    F, CV, _ = pool
    arch = ParetoArchive(len(F) + 1)
    for rows in np.array_split(np.arange(len(F)), n_batches):
        arch.add(Population.new(X=F[rows], F=F[rows], G=CV[rows, None]))
    keep = select_archive(F, CV, len(F) + 1)
    if not np.any(CV <= 0):
        assert np.array_equal(arch.F, F[keep])
        return
    got = arch.F[np.lexsort(arch.F.T[::-1])]
    want = F[keep][np.lexsort(F[keep].T[::-1])]
    assert np.array_equal(got, want)


def test_amoabc_archive_pruning_option():
    from pymoo.optimize import minimize
    from pymoo.problems import get_problem

    from pymoo_abc import AMOABC

    with pytest.raises(ValueError, match="archive_pruning"):
        AMOABC(archive_pruning="hypervolume")
    problem = get_problem("zdt1")
    runs = {p: minimize(problem, AMOABC(archive_pruning=p), ("n_eval", 5000), seed=2)
            for p in ("auto", "hv", "pcd")}
    assert np.array_equal(runs["auto"].F, runs["hv"].F)
    assert not np.array_equal(runs["hv"].F, runs["pcd"].F)
    assert len(runs["hv"].F) == len(runs["pcd"].F) == 100
    # which keeps more hypervolume of the same set: test_hv_pruning_keeps_more_hypervolume_...


def test_quality_floor_on_dtlz2_with_hv_pruning():
    # measured 0.7567-0.7572 over seeds 1-11 at 10,000 evaluations (pymoo's crowding pruning,
    # archive_pruning="crowding": 0.7445-0.7479)
    from pymoo.optimize import minimize
    from pymoo.problems import get_problem

    from pymoo_abc import AMOABC

    res = minimize(get_problem("dtlz2", n_obj=3), AMOABC(), ("n_eval", 10000), seed=4)
    assert HV(ref_point=np.full(3, 1.1))(res.F) > 0.752


def test_would_enter_is_what_add_lets_in():
    rng = np.random.default_rng(5)
    arch = ParetoArchive(1000)
    F0 = rng.random((60, 2))
    arch.add(Population.new(X=F0, F=F0, CV=np.zeros((60, 1))), F0, F0, np.zeros(60))
    F = np.vstack([rng.random((40, 2)), arch.F[:3]])  # the last three equal members
    CV = np.where(rng.random(len(F)) < 0.2, 1.0, 0.0)
    CV[0] = np.nan
    enter = arch.would_enter(F, CV)
    assert not enter[0] and not enter[-3:].any()
    for i in range(len(F)):  # one at a time, into a copy of the unchanged archive
        trial = ParetoArchive(1000)
        trial.add(arch.pop, arch.X, arch.F, arch.CV)
        new = Population.new(X=F[i:i + 1], F=F[i:i + 1])
        trial.add(new, F[i:i + 1], F[i:i + 1], CV[i:i + 1])
        assert enter[i] == any(ind is new[0] for ind in trial.pop)


def test_would_enter_while_nothing_feasible_is_archived():
    arch = ParetoArchive(10)
    assert arch.would_enter(np.ones((2, 2)), np.array([1.0, np.inf])).tolist() == [True, False]
    F = np.ones((1, 2))
    arch.add(Population.new(X=F, F=F), F, F, np.array([2.0]))
    assert not arch.feasible
    got = arch.would_enter(np.zeros((3, 2)), np.array([1.0, 2.0, 0.0]))
    assert got.tolist() == [True, False, True]
