"""Names the command understands: algorithms and problems, each mapped to a factory.

Problems are either arenas (a catalogue name from :func:`problems.list_arenas` or the path of an
arena file), solved as a :class:`problems.MultiRobotPathProblem` with the arena's own objectives,
or pymoo multi-objective test problems by name (``zdt1``, ``dtlz2``, ...). Algorithms are AMOABC
in its variants and pymoo's NSGA-II, MOEA/D and MOPSO-CD.

Unknown names raise :class:`~pymoo_abc.cli.errors.CliError` listing the known ones.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pymoo_abc.validation import check_choice

from .errors import CliError, checked

# --------------------------------------------------------------------------------------------
# pymoo test problems
# --------------------------------------------------------------------------------------------

#: pymoo multi-objective test problems offered by name: those whose Pareto front pymoo computes
#: offline (others, e.g. TNK or DTLZ5-7, download theirs, which a benchmark must not depend on).
PYMOO_PROBLEMS: tuple[str, ...] = (
    "zdt1", "zdt2", "zdt3", "zdt4", "zdt6",
    "dtlz1", "dtlz2", "dtlz3", "dtlz4",
    "bnh", "srn", "truss2d", "mw1", "mw3", "c1dtlz1",
)  # fmt: skip

#: Problems whose reference point is the fixed 1.1 per objective of the algorithm benchmark.
UNIT_REFERENCE_PREFIXES: tuple[str, ...] = ("zdt", "dtlz")

#: Default number of interior waypoints per robot of an arena problem (raised when an exact
#: shortest path has more corners, see :func:`default_waypoints`).
MIN_WAYPOINTS = 6


def known_arenas() -> list[str]:
    """Catalogue arena names."""
    from problems import list_arenas

    return list(list_arenas())


def is_arena_file(name: str) -> bool:
    """Whether ``name`` looks like the path of an arena file rather than a catalogue name."""
    return name.endswith(".toml") or os.sep in name or "/" in name


def load_arena_cli(name: str):
    """Load an arena by catalogue name or file path, turning every failure into a CliError."""
    from problems import list_arenas, load_arena

    if is_arena_file(name):
        if not os.path.isfile(name):
            raise CliError(f"arena file not found: {name}")
    elif name not in list_arenas():  # noqa: SIM114
        raise CliError(
            f"unknown arena {name!r}; known arenas: {', '.join(list_arenas())} "
            "(or give the path of an arena .toml file)"
        )
    try:
        return load_arena(name)
    except Exception as exc:  # noqa: BLE001 - ValueError, TOMLDecodeError, OSError, ...
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        if msg.startswith(str(name)):
            raise CliError(f"bad arena file {msg}") from None
        raise CliError(f"cannot load arena {name}: {msg}") from None


def default_waypoints(arena, shortest) -> int:
    """Interior waypoints per robot: enough to hold every exact shortest path's corners.

    ``max(MIN_WAYPOINTS, c + 2)`` where ``c`` is the largest number of interior corners of any
    robot's exact shortest path; the two spare waypoints let a robot detour around another.
    """
    corners = max(len(shortest(arena, i)[1]) - 2 for i in range(arena.n_robots))
    return max(MIN_WAYPOINTS, corners + 2)


# --------------------------------------------------------------------------------------------
# problem specifications
# --------------------------------------------------------------------------------------------


@dataclass
class ProblemSpec:
    """A named benchmark problem: how to build it, seed it and judge its fronts.

    Parameters
    ----------
    name : str
        Name used in file names and tables (catalogue name, file stem or pymoo name).
    kind : {"arena", "pymoo"}
        Where the problem comes from.
    source : str
        Catalogue name, arena file path or pymoo problem name.
    objectives : tuple of str or None
        Arena objectives (None: the arena's metadata, else ``("length", "smoothness")``).
    n_waypoints : int or None
        Interior waypoints per robot (None: :func:`default_waypoints`).
    sampling_kind : {"prioritized", "detour", "reference", "random"}
        Initial population of arena problems (see :meth:`sampling`); pymoo problems always
        use the algorithm's own (random) sampling.
    """

    name: str
    kind: str
    source: str
    objectives: tuple[str, ...] | None = None
    n_waypoints: int | None = None
    sampling_kind: str = "prioritized"
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    # -- construction ----------------------------------------------------------------------
    def build(self):
        """The pymoo problem (cached)."""
        if "problem" not in self._cache:
            self._cache["problem"] = self._build()
        return self._cache["problem"]

    def _build(self):
        if self.kind == "pymoo":
            from pymoo.problems import get_problem

            return get_problem(self.source)
        from problems import MultiRobotPathProblem, shortest_path

        arena = load_arena_cli(self.source)
        objectives = self.objectives
        if objectives is None:
            objectives = tuple(arena.metadata.get("objectives", ("length", "smoothness")))
        timing = arena.metadata.get("timing", "none")
        n_wp = self.n_waypoints
        try:
            if n_wp is None:
                n_wp = default_waypoints(arena, shortest_path)
            return MultiRobotPathProblem(
                arena, n_waypoints=n_wp, objectives=tuple(objectives), timing=timing
            )
        except ValueError as exc:
            raise CliError(f"problem {self.name}: {exc}") from None

    @property
    def is_arena(self) -> bool:
        """Whether this is a multi-robot path problem."""
        return self.kind == "arena"

    def sampling(self):
        """Initial sampling shared by every algorithm on this problem (None: the algorithm's own).

        Arena problems, for every algorithm alike: ``"prioritized"`` (default)
        :class:`problems.PrioritizedSampling` — prioritized planning (exact shortest paths,
        the smallest waits and short detours that keep each robot clear of those planned
        before it) and perturbations of that plan; ``"detour"``
        :class:`problems.DetourSampling` — exact shortest paths, detours around the robots'
        meetings and perturbations; ``"reference"`` :class:`problems.ReferencePathSampling`;
        ``"random"`` the algorithm's own uniform sampling. pymoo problems use the algorithm's
        own sampling.
        """
        cls = _SAMPLING_CLASSES[self.sampling_kind] if self.is_arena else None
        if cls is None:
            return None
        import problems

        return getattr(problems, cls)()

    # -- judging ---------------------------------------------------------------------------
    def pareto_front(self) -> np.ndarray | None:
        """The analytic Pareto front (pymoo problems), None when unknown (arenas)."""
        if self.is_arena:
            return None
        try:
            pf = self.build().pareto_front()
        except Exception:  # noqa: BLE001 - some pymoo problems have none
            return None
        return None if pf is None else np.asarray(pf, dtype=float)

    def reference_point(self) -> tuple[np.ndarray, str]:
        """The hypervolume reference point and the rule that produced it (never from runs)."""
        from .reference import reference_point

        return reference_point(self)


def known_problems() -> list[str]:
    """Every problem name the command accepts (arena names first)."""
    return known_arenas() + list(PYMOO_PROBLEMS)


#: Initial populations offered for arena problems: the :mod:`problems` class of each name
#: (None: the algorithm's own uniform sampling); see :meth:`ProblemSpec.sampling`.
_SAMPLING_CLASSES = {
    "prioritized": "PrioritizedSampling",
    "detour": "DetourSampling",
    "reference": "ReferencePathSampling",
    "random": None,
}
SAMPLINGS: tuple[str, ...] = tuple(_SAMPLING_CLASSES)


def get_problem_spec(
    name: str,
    objectives: tuple[str, ...] | None = None,
    n_waypoints: int | None = None,
    sampling: str = "prioritized",
) -> ProblemSpec:
    """Resolve a problem name (catalogue arena, arena file or pymoo test problem).

    Raises
    ------
    CliError
        For an unknown name (listing the known ones) or a missing arena file.
    """
    checked(check_choice, "sampling", sampling, SAMPLINGS)
    low = name.lower()
    if low in PYMOO_PROBLEMS:
        return ProblemSpec(name=low, kind="pymoo", source=low)
    if is_arena_file(name):
        if not os.path.isfile(name):
            raise CliError(f"arena file not found: {name}")
        stem = os.path.splitext(os.path.basename(name))[0]
        return ProblemSpec(stem, "arena", name, objectives, n_waypoints, sampling)
    if name in known_arenas():
        return ProblemSpec(name, "arena", name, objectives, n_waypoints, sampling)
    raise CliError(
        f"unknown problem {name!r}; known problems: {', '.join(known_problems())} "
        "(or the path of an arena .toml file)"
    )


# --------------------------------------------------------------------------------------------
# algorithms
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AlgorithmSpec:
    """A named algorithm configuration.

    Parameters
    ----------
    name : str
        Name on the command line and in result files.
    description : str
        One line for ``--help`` and reports.
    factory : callable
        ``factory(n_obj, sampling, **options) -> pymoo Algorithm``; ``sampling`` None means its
        default; ``options`` are keyword arguments of the algorithm overriding its defaults.
    penalty : bool
        Run constrained problems through :class:`~pymoo_abc.cli.penalty.PenaltyOnAllObjectives`
        (the algorithm has no constraint handling) and judge its front on the original problem.
    """

    name: str
    description: str
    factory: Callable
    penalty: bool = False

    def build(self, n_obj: int, sampling=None, **options):
        """A fresh algorithm instance for a problem with ``n_obj`` objectives."""
        return self.factory(n_obj, sampling, **options)


def _sampling_kw(sampling) -> dict:
    return {} if sampling is None else {"sampling": sampling}


def _amoabc(phi: str | None = None, weighted: bool = False) -> Callable:
    def factory(n_obj: int, sampling, **options):
        from pymoo_abc import AMOABC

        kw = _sampling_kw(sampling)
        if phi is not None:
            kw["phi"] = phi
        if weighted:
            kw["weights"] = np.full(n_obj, 1.0 / n_obj)
        kw.update(options)
        return AMOABC(**kw)

    return factory


def _nsga2(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.nsga2 import NSGA2

    return NSGA2(**{"pop_size": 100, **_sampling_kw(sampling), **options})


def moead_ref_dirs(n_obj: int) -> np.ndarray:
    """pymoo's Das-Dennis reference directions: 100 for 2 objectives, 91 for 3, else ~100."""
    from pymoo.util.ref_dirs import get_reference_directions

    partitions = {2: 99, 3: 12, 4: 6, 5: 4}.get(n_obj, 3)
    return get_reference_directions("das-dennis", n_obj, n_partitions=partitions)


def _moead(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.moead import MOEAD

    return MOEAD(**{"ref_dirs": moead_ref_dirs(n_obj), **_sampling_kw(sampling), **options})


def _mopso_cd(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.mopso_cd import MOPSO_CD

    return MOPSO_CD(**{"archive_size": 100, **_sampling_kw(sampling), **options})


_RULE_TEXT = {
    None: "AMOABC with the project's default settings",
    "abc": "AMOABC with the classic ABC coefficient phi ~ U[-1, 1]",
    "amoabc1": "AMOABC with the paper's rule 1 (Eq. 10), other settings default",
    "amoabc2": "AMOABC with the paper's rule 2 (Eq. 11), other settings default",
    "amoabc3": "AMOABC with the paper's rule 3 (Eqs. 12-13), other settings default",
}


def _build_algorithms() -> dict[str, AlgorithmSpec]:
    algos: dict[str, AlgorithmSpec] = {}
    for phi, text in _RULE_TEXT.items():
        name = "amoabc" if phi is None else phi
        algos[name] = AlgorithmSpec(name, text, _amoabc(phi))
        algos[f"{name}-ws"] = AlgorithmSpec(
            f"{name}-ws", text + ", weighted-sum mode (equal weights)", _amoabc(phi, True)
        )
    algos["nsga2"] = AlgorithmSpec("nsga2", "pymoo NSGA-II, population 100", _nsga2)
    algos["moead"] = AlgorithmSpec(
        "moead",
        "pymoo MOEA/D, Das-Dennis reference directions (100 for 2 objectives, 91 for 3); "
        "constraints as a penalty on every objective",
        _moead,
        penalty=True,
    )
    algos["mopso_cd"] = AlgorithmSpec(
        "mopso_cd",
        "pymoo MOPSO-CD, archive 100 (not reproducible from its seed in pymoo 0.6.2); "
        "constraints as a penalty on every objective",
        _mopso_cd,
        penalty=True,
    )
    return algos


#: Every algorithm name the command accepts.
ALGORITHMS: dict[str, AlgorithmSpec] = _build_algorithms()


def get_algorithm_spec(name: str) -> AlgorithmSpec:
    """Resolve an algorithm name; unknown names raise a CliError listing the known ones."""
    spec = ALGORITHMS.get(name.lower())
    if spec is None:
        raise CliError(f"unknown algorithm {name!r}; known algorithms: {', '.join(ALGORITHMS)}")
    return spec
