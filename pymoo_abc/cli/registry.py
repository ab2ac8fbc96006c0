"""Names the command understands: algorithms and problems, each mapped to a factory.

Problems are either arenas (a catalogue name from :func:`problems.list_arenas` or the path of an
arena file), solved as a :class:`problems.MultiRobotPathProblem` with the arena's own objectives,
or pymoo multi-objective test problems by name (``zdt1``, ``dtlz2``, ``wfg1``, ...; each built with
the explicit arguments of :data:`PYMOO_TABLE`), also named a suite at a time (:data:`SUITES`).
Algorithms are AMOABC in its variants and pymoo's NSGA-II, MOEA/D, MOPSO-CD, SMS-EMOA, AGE-MOEA
(needs numba, the ``agemoea`` extra), SPEA2, NSGA-III, U-NSGA-III and C-TAEA.

Unknown names raise :class:`~pymoo_abc.cli.errors.CliError` listing the known ones.
"""

from __future__ import annotations

import copy
import importlib.util
import os
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pymoo_abc.validation import check_choice

from .errors import CliError, checked

# --------------------------------------------------------------------------------------------
# pymoo test problems
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PymooEntry:
    """A pymoo test problem offered by name.

    Parameters
    ----------
    source : str
        pymoo's name of the problem (:func:`pymoo.problems.get_problem`).
    kwargs : dict
        Constructor arguments, explicit even where they are pymoo's defaults.
    front : {"pymoo", "wfg-linear", "wfg-concave"} or None
        Where the analytic Pareto front (for IGD+) comes from: pymoo's own, computed offline;
        pymoo's formula for the linear (WFG3) or concave (WFG4-9) WFG front times the scales
        ``S``; None when pymoo has none offline (it downloads DTLZ5-7's, TNK's, OSY's and MW7's,
        and WFG1-8's is a random sample that differs from call to call).
    """

    source: str
    kwargs: dict = field(default_factory=dict)
    front: str | None = "pymoo"


#: WFG with 2 objectives and 24 variables: pymoo's position parameter ``k = 4`` (its default for
#: 2 objectives; pymoo requires ``k >= 4``), so the distance parameter is ``l = 20``.
WFG_KWARGS = {"n_var": 24, "n_obj": 2, "k": 4}


def _table() -> dict[str, PymooEntry]:
    zdt = {"zdt1": 30, "zdt2": 30, "zdt3": 30, "zdt4": 10, "zdt6": 10}
    table = {n: PymooEntry(n, {"n_var": v}) for n, v in zdt.items()}
    for i in range(1, 8):
        kwargs = {"n_var": 7 if i == 1 else 10, "n_obj": 3}
        table[f"dtlz{i}"] = PymooEntry(f"dtlz{i}", kwargs, "pymoo" if i <= 4 else None)
    wfg_fronts = [None, None, "wfg-linear"] + ["wfg-concave"] * 5 + ["pymoo"]
    for i, front in enumerate(wfg_fronts, start=1):
        table[f"wfg{i}"] = PymooEntry(f"wfg{i}", dict(WFG_KWARGS), front)
    for name in ("bnh", "srn", "truss2d"):
        table[name] = PymooEntry(name)
    table["tnk"], table["osy"] = PymooEntry("tnk", front=None), PymooEntry("osy", front=None)
    for name in ("mw1", "mw2", "mw3", "mw7"):
        table[name] = PymooEntry(name, {"n_var": 15}, None if name == "mw7" else "pymoo")
    table["c1dtlz1"] = PymooEntry("c1dtlz1", {"n_var": 7, "n_obj": 3})
    table["c1dtlz1_12"] = PymooEntry("c1dtlz1", {"n_var": 12, "n_obj": 3})
    table["c2dtlz2"] = PymooEntry("c2dtlz2", {"n_var": 12, "n_obj": 3})
    return table


#: pymoo multi-objective test problems offered by name, with their constructor arguments: DTLZ
#: with 3 objectives, WFG with 2 objectives and 24 variables, ``c1dtlz1`` with 7 variables (the
#: issue 10 setting) and ``c1dtlz1_12`` pymoo's default C1-DTLZ1 (12 variables).
PYMOO_TABLE: dict[str, PymooEntry] = _table()

#: Every pymoo problem name, in the order of :data:`PYMOO_TABLE`.
PYMOO_PROBLEMS: tuple[str, ...] = tuple(PYMOO_TABLE)

_CONSTRAINED = ("bnh", "tnk", "osy", "mw1", "mw2", "mw3", "mw7", "c1dtlz1", "c1dtlz1_12", "c2dtlz2")

#: Named sets of problems for ``bench --suite``: ``standard`` is all of the others (31 problems).
SUITES: dict[str, tuple[str, ...]] = {
    "zdt": ("zdt1", "zdt2", "zdt3", "zdt4", "zdt6"),
    "dtlz": tuple(f"dtlz{i}" for i in range(1, 8)),
    "wfg": tuple(f"wfg{i}" for i in range(1, 10)),
    "constrained": _CONSTRAINED,
}
SUITES["standard"] = tuple(n for names in SUITES.values() for n in names)


def suite_problems(name: str) -> tuple[str, ...]:
    """The problems of suite ``name`` (case is ignored); an unknown name raises a CliError."""
    names = SUITES.get(name.lower())
    if names is None:
        raise CliError(f"unknown suite {name!r}; known suites: {', '.join(SUITES)}")
    return names


def _wfg_front(problem, shape: str) -> np.ndarray:
    """pymoo's formula of a linear or concave WFG front: Das-Dennis directions (on the sphere for
    concave) times the scales ``S`` (active in pymoo for WFG9, commented out for WFG3-8)."""
    from pymoo.problems.many import generic_sphere, get_ref_dirs

    dirs = get_ref_dirs(problem.n_obj)
    return (dirs if shape == "wfg-linear" else generic_sphere(dirs)) * problem.S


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

            entry = PYMOO_TABLE[self.source]
            return get_problem(entry.source, **entry.kwargs)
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
        """The analytic Pareto front (pymoo problems, cached), None when unknown.

        Never downloads: problems whose front pymoo would fetch from the network, or sample at
        random, have none here (:attr:`PymooEntry.front`), and neither have arenas.
        """
        if "front" not in self._cache:
            self._cache["front"] = self._pareto_front()
        return self._cache["front"]

    def _pareto_front(self) -> np.ndarray | None:
        front = None if self.is_arena else PYMOO_TABLE[self.source].front
        if front is None:
            return None
        if front != "pymoo":
            return _wfg_front(self.build(), front)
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
    needs : tuple of (str, str) or None
        ``(module, extra)``: an optional package the algorithm imports and the ``pymoo-abc``
        extra that installs it; :func:`get_algorithm_spec` refuses the name without it.
    """

    name: str
    description: str
    factory: Callable
    penalty: bool = False
    needs: tuple[str, str] | None = None

    def missing(self) -> str | None:
        """One line naming the missing optional package and its extra, None when all is there."""
        if self.needs is None:
            return None
        module, extra = self.needs
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):  # a module set to None in sys.modules
            found = False
        if found:
            return None
        return f"algorithm {self.name} needs {module}: pip install 'pymoo-abc[{extra}]'"

    def build(self, n_obj: int, sampling=None, **options):
        """A fresh algorithm instance for a problem with ``n_obj`` objectives.

        Deep-copied, as pymoo's ``minimize`` does: several pymoo algorithms take stateful
        operators as default arguments (SPEA2's survival keeps its normalisation), one object
        shared by every instance of a process, so a run would inherit the last run's state. The
        start ``sampling`` stays the object given (shared by every algorithm alike).
        """
        memo = {} if sampling is None else {id(sampling): sampling}
        return copy.deepcopy(self.factory(n_obj, sampling, **options), memo)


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
    """pymoo's Das-Dennis reference directions: 100 for 2 objectives, 91 for 3, else ~100.

    The directions (and so the population) of MOEA/D, NSGA-III, U-NSGA-III and C-TAEA.
    """
    from pymoo.util.ref_dirs import get_reference_directions

    partitions = {2: 99, 3: 12, 4: 6, 5: 4}.get(n_obj, 3)
    return get_reference_directions("das-dennis", n_obj, n_partitions=partitions)


def _moead(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.moead import MOEAD

    return MOEAD(**{"ref_dirs": moead_ref_dirs(n_obj), **_sampling_kw(sampling), **options})


def _smsemoa(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.sms import SMSEMOA

    return SMSEMOA(**{"pop_size": 100, **_sampling_kw(sampling), **options})


def _agemoea(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.age import AGEMOEA

    return AGEMOEA(**{"pop_size": 100, **_sampling_kw(sampling), **options})


def _spea2(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.spea2 import SPEA2

    return SPEA2(**{"pop_size": 100, **_sampling_kw(sampling), **options})


def _nsga3(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.nsga3 import NSGA3

    return NSGA3(**{"ref_dirs": moead_ref_dirs(n_obj), **_sampling_kw(sampling), **options})


def _unsga3(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.unsga3 import UNSGA3

    return UNSGA3(**{"ref_dirs": moead_ref_dirs(n_obj), **_sampling_kw(sampling), **options})


def _ctaea(n_obj: int, sampling, **options):
    from pymoo.algorithms.moo.ctaea import CTAEA

    return CTAEA(**{"ref_dirs": moead_ref_dirs(n_obj), **_sampling_kw(sampling), **options})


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


_DIRS = "Das-Dennis directions, population = directions (100 for 2 objectives, 91 for 3)"

#: pymoo's strongest peers (issue 10): name, description, factory, optional package. None needs
#: a penalty: pymoo's survival of each ranks feasible solutions first, then by violation.
_PEERS = [
    ("smsemoa", "pymoo SMS-EMOA, population 100", _smsemoa, None),
    ("agemoea", "pymoo AGE-MOEA, population 100 (needs numba)", _agemoea, ("numba", "agemoea")),
    ("spea2", "pymoo SPEA2, population and archive 100", _spea2, None),
    ("nsga3", f"pymoo NSGA-III, {_DIRS}", _nsga3, None),
    ("unsga3", f"pymoo U-NSGA-III, {_DIRS}", _unsga3, None),
    ("ctaea", f"pymoo C-TAEA (made for constrained problems, runs unconstrained ones), {_DIRS}",
     _ctaea, None),
]  # fmt: skip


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
    for name, text, factory, needs in _PEERS:
        algos[name] = AlgorithmSpec(name, text, factory, needs=needs)
    return algos


#: Every algorithm name the command accepts.
ALGORITHMS: dict[str, AlgorithmSpec] = _build_algorithms()


def get_algorithm_spec(name: str) -> AlgorithmSpec:
    """Resolve an algorithm name; unknown names raise a CliError listing the known ones.

    An algorithm whose optional package is missing (:meth:`AlgorithmSpec.missing`) raises a
    CliError naming the extra to install.
    """
    spec = ALGORITHMS.get(name.lower())
    if spec is None:
        raise CliError(f"unknown algorithm {name!r}; known algorithms: {', '.join(ALGORITHMS)}")
    missing = spec.missing()
    if missing is not None:
        raise CliError(missing)
    return spec
