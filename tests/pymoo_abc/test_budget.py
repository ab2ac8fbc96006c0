"""Reading evaluation / generation limits from pymoo termination trees."""

import math

from pymoo.core.termination import NoTermination, TerminateIfAll, TerminateIfAny
from pymoo.termination import get_termination
from pymoo.termination.collection import TerminationCollection
from pymoo.termination.default import DefaultMultiObjectiveTermination
from pymoo.termination.robust import RobustTermination

from pymoo_abc.budget import max_evaluations, max_generations


def test_leaves():
    assert max_evaluations(get_termination("n_eval", 500)) == 500
    assert max_generations(get_termination("n_gen", 7)) == 7
    assert max_evaluations(get_termination("n_gen", 7)) == math.inf
    assert max_evaluations(NoTermination()) == math.inf
    assert max_evaluations(None) == math.inf


def test_nested():
    default = DefaultMultiObjectiveTermination(n_max_evals=3000, n_max_gen=40)
    assert max_evaluations(default) == 3000
    assert max_generations(default) == 40
    anyof = TerminateIfAny(get_termination("n_eval", 900), get_termination("n_eval", 400))
    assert max_evaluations(anyof) == 400
    coll = TerminationCollection(get_termination("time", 3), get_termination("n_eval", 800))
    assert max_evaluations(coll) == 800
    assert max_evaluations(RobustTermination(get_termination("n_eval", 123))) == 123
    allof = TerminateIfAll(get_termination("n_eval", 900), get_termination("n_eval", 400))
    assert max_evaluations(allof) == 900
    mixed = TerminateIfAll(get_termination("n_eval", 900), get_termination("n_gen", 4))
    assert max_evaluations(mixed) == math.inf
