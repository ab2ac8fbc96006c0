"""The paper's reported results (Tables 9, 10, 12 and 14), transcribed for the reproduce report.

Structure: ``PAPER[arena][(rule, mode)]`` -> ``{"length": [...], "second": [...] or value,
"time": seconds}`` per robot, ``mode`` in ``{"pareto", "weighted"}``. Table 9's second column
("Max. Dist.") is one number per run; Tables 10 and 12 give smoothness per robot (the unit is not
stated; the magnitudes suggest degrees); Table 14 gives one block without saying which rule or mode
produced it (stored under ``("any", "pareto")``), with smoothness values of order 0.005.
The "Time" entries are the authors' MATLAB run times in seconds (Tables 10 and 12), not travel
times.
"""

from __future__ import annotations

PAPER: dict = {
    "case1": {  # Table 9: Total Dist. per robot, Max. Dist. per run
        ("amoabc1", "pareto"): {"length": [9.0902, 9.7857], "second": 24.796},
        ("amoabc1", "weighted"): {"length": [9.0379, 9.8049], "second": 24.601},
        ("amoabc2", "pareto"): {"length": [9.0785, 9.7898], "second": 27.256},
        ("amoabc2", "weighted"): {"length": [9.0342, 13.603], "second": 24.593},
        ("amoabc3", "pareto"): {"length": [9.0809, 9.7916], "second": 25.824},
        ("amoabc3", "weighted"): {"length": [9.0401, 9.7351], "second": 25.645},
    },
    "case2_three": {  # Table 10
        ("amoabc1", "pareto"): {
            "length": [17.986, 23.033, 24.094],
            "second": [138.8049, 41.8090, 50.9040],
            "time": 0.0016319,
        },
        ("amoabc1", "weighted"): {
            "length": [18.499, 23.26, 24.042],
            "second": [180.6482, 42.4443, 45.4985],
            "time": 0.0022833,
        },
        ("amoabc2", "pareto"): {
            "length": [17.973, 24.523, 24.277],
            "second": [137.4910, 36.1194, 58.3056],
            "time": 0.0022422,
        },
        ("amoabc2", "weighted"): {
            "length": [20.023, 23.252, 24.204],
            "second": [155.4062, 43.5437, 58.4204],
            "time": 0.002549,
        },
        ("amoabc3", "pareto"): {
            "length": [17.99, 23.154, 24.057],
            "second": [125.0118, 41.2277, 68.5620],
            "time": 0.0023847,
        },
        ("amoabc3", "weighted"): {
            "length": [17.996, 23.066, 24.06],
            "second": [125.5722, 42.6099, 67.4265],
            "time": 0.002619,
        },
    },
    "case2_four": {  # Table 12 (blocks in the order AMOABC1, 2, 3)
        ("amoabc1", "pareto"): {
            "length": [25.268, 22.057, 17.565, 21.507],
            "second": [80.6051, 72.0332, 71.0066, 72.7805],
            "time": 0.0016975,
        },
        ("amoabc1", "weighted"): {
            "length": [25.247, 22.088, 17.572, 21.443],
            "second": [80.8084, 71.3188, 70.7204, 72.7805],
            "time": 0.0039721,
        },
        ("amoabc2", "pareto"): {
            "length": [25.652, 22.739, 17.709, 21.1],
            "second": [80.2377, 68.9661, 67.9659, 69.2769],
            "time": 0.0026271,
        },
        ("amoabc2", "weighted"): {
            "length": [25.313, 19.507, 17.591, 21.646],
            "second": [81.9754, 73.4348, 74.5802, 69.2769],
            "time": 0.0042993,
        },
        ("amoabc3", "pareto"): {
            "length": [25.473, 19.292, 17.668, 21.193],
            "second": [79.4289, 81.2843, 80.7694, 69.7633],
            "time": 0.0019177,
        },
        ("amoabc3", "weighted"): {
            "length": [25.529, 20.217, 17.678, 21.214],
            "second": [82.2786, 74.3082, 92.7093, 69.7633],
            "time": 0.0040767,
        },
    },
    "case3": {  # Table 14: one block, rule and mode not stated
        ("any", "pareto"): {
            "length": [14.17, 10.041, 10.308, 10.889, 12.571],
            "second": [0.0027, 0.0052, 0.01, 0.0070, 0.0052],
        },
    },
}

#: Table number per arena.
TABLES = {"case1": 9, "case2_three": 10, "case2_four": 12, "case3": 14}
#: The paper's arenas, in the order of its tables.
ARENAS: tuple[str, ...] = tuple(TABLES)

#: The paper's settings (section 6): maximum cycle 120, limit 50, one scout per cycle,
#: 3 food sources for case 1 and 4 for cases 2 and 3, 10 runs.
PAPER_CYCLES = 120
PAPER_LIMIT = 50
PAPER_SCOUTS = 1
PAPER_SOURCES = {"case1": 3, "case2_three": 4, "case2_four": 4, "case3": 4}
PAPER_RUNS = 10
RULES = ("amoabc1", "amoabc2", "amoabc3")
MODES = ("pareto", "weighted")
