"""Tests for problems/catalogue.py and docs/scripts/{generate_arenas,reference_table}.py."""

import importlib.util
import itertools
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import box

from problems.arena import Arena
from problems.catalogue import ARENA_DIR, list_arenas, load_arena, save_arena

SCRIPTS = Path(__file__).resolve().parents[2] / "docs" / "scripts"


def load_script(name):
    """A maintenance script of docs/scripts/ (not part of the installed package), by path."""
    spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


generate_arenas = load_script("generate_arenas")

PAPER = {
    # name: (bounds, n_robots, n_obstacles, objectives)
    "case1": ((0, 0, 11, 11), 2, 2, ["length", "separation"]),
    "case2_three": ((0, 0, 20, 20), 3, 4, ["length", "smoothness"]),
    "case2_four": ((0, 0, 20, 20), 4, 4, ["length", "smoothness"]),
    "case3": ((0, 0, 10, 10), 5, 5, ["length", "smoothness", "makespan"]),
}


def test_list_arenas():
    names = list_arenas()
    assert names == sorted(names)
    assert set(PAPER) | {"crossing10", "warehouse20"} <= set(names)


@pytest.mark.parametrize("name", sorted(PAPER))
def test_paper_arenas(name):
    bounds, n_robots, n_obstacles, objectives = PAPER[name]
    a = load_arena(name)
    assert a.name == name
    assert a.bounds == bounds
    assert (a.n_robots, a.n_obstacles) == (n_robots, n_obstacles)
    assert a.robot_radius == 0.1 and a.clearance == 0.0
    assert a.metadata["objectives"] == objectives
    assert len(a.metadata["paper_lengths"]) == n_robots
    # paper lengths can never be below the straight line
    straight = np.linalg.norm(a.targets - a.starts, axis=1)
    assert np.all(np.array(a.metadata["paper_lengths"]) >= straight - 1e-9)


def test_transcription_spot_checks():
    a = load_arena("case1")
    assert a.metadata["paper_lengths"] == [9.0902, 9.7857]
    np.testing.assert_array_equal(a.robots[1], [[2.5, 4], [10, 10]])
    b = load_arena("case2_three")
    assert b.metadata["paper_lengths"] == [17.986, 23.033, 24.094]
    np.testing.assert_array_equal(b.robots[2], [[13.25, 1.75], [9, 9.5]])
    c = load_arena("case2_four")
    assert c.metadata["paper_lengths"] == [25.268, 22.057, 17.565, 21.507]
    np.testing.assert_array_equal(c.robots[3], [[10.75, 14], [10.75, 4.5]])
    assert c.obstacles[3].equals(b.obstacles[3])
    assert c.obstacles[3].area == pytest.approx(44.0)
    d = load_arena("case3")
    assert d.metadata["paper_lengths"] == [14.17, 10.041, 10.308, 10.889, 12.571]
    np.testing.assert_array_equal(d.robots[4], [[0, 7.5], [10, 0]])
    np.testing.assert_allclose(
        np.asarray(d.obstacles[4].exterior.coords)[:-1],
        [[1.3, 6.6], [2.7, 6.9], [2.2, 7.7], [1.3, 7.7]],
    )


def test_paper_obstacles_disjoint():
    for name in PAPER:
        obs = load_arena(name).obstacles
        for p, q in itertools.combinations(obs, 2):
            assert not p.intersects(q)


@pytest.mark.parametrize("name", list_arenas())
def test_round_trip(name, tmp_path):
    a = load_arena(name)
    path = save_arena(a, tmp_path / "copy.toml", header="a copy\nof an arena")
    text = path.read_text()
    assert text.startswith("# a copy\n# of an arena\n")
    assert load_arena(path) == a
    assert load_arena(str(path)) == a


def test_round_trip_metadata_and_default_name(tmp_path):
    a = Arena(
        (0, 0, 5, 5),
        [[(1, 1), (2, 1), (2, 2)]],
        [((0, 0), (5, 5))],
        robot_radius=0.25,
        metadata={"note": 'quote " and ünïcode', "n": 3, "ok": True, "nested": {"a b": [1.5]}},
    )
    p = save_arena(a, tmp_path / "unnamed.toml")
    b = load_arena(p)
    assert b.name == "unnamed"  # from the file name
    assert b.with_(name=None) == a
    with pytest.raises(ValueError, match="cannot write metadata.bad"):
        save_arena(a.with_(metadata={"bad": None}), tmp_path / "x.toml")
    with pytest.raises(ValueError, match="arena must be an Arena"):
        save_arena({"bounds": 1}, tmp_path / "x.toml")


def test_unknown_name_lists_known():
    with pytest.raises(ValueError, match="unknown arena 'case4'; known arenas: case1, case2_four"):
        load_arena("case4")
    with pytest.raises(ValueError, match="name_or_path must be"):
        load_arena(3)


GOOD = """
bounds = [0, 0, 10, 10]
[[robots]]
start = [1, 1]
target = [9, 9]
[[obstacles]]
vertices = [[4, 4], [6, 4], [6, 6], [4, 6]]
"""


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("bounds = [0, 0, 10, 10\n", "invalid TOML"),
        (GOOD + "colour = 'red'\n", "unknown key"),
        (GOOD.replace("bounds = [0, 0, 10, 10]", ""), "missing required key 'bounds'"),
        ("bounds = [0, 0, 1, 1]\n", "missing required key 'robots'"),
        ("bounds = [0, 0, 1, 1]\nrobots = 3\n", "'robots' must be an array of tables"),
        (GOOD.replace("target = [9, 9]", ""), "robot 0: needs both 'start' and 'target'"),
        (GOOD.replace("target = [9, 9]", "target = [1, 1]"), r"robot 0: start equals target"),
        (GOOD.replace("vertices", "points"), "obstacle 0: needs a 'vertices' list"),
        (GOOD.replace("start = [1, 1]", "start = [5, 5]"), r"robot 0 start \(5, 5\) lies inside"),
        (GOOD.replace("[4, 6]]", "[4, 6]]\ncolour = 1"), "obstacle 0: unknown key"),
        (GOOD.replace("[6, 6], [4, 6]", "[4, 6], [6, 6]"), "obstacle 0 is not a valid polygon"),
        (GOOD + "[metadata]\nx = 1\n", None),
        ("metadata = 3\n" + GOOD, "'metadata' must be a table"),
    ],
)
def test_malformed_files(tmp_path, text, match):
    path = tmp_path / "broken.toml"
    path.write_text(text)
    if match is None:
        assert load_arena(path).metadata == {"x": 1}
        return
    with pytest.raises(ValueError, match=match) as info:
        load_arena(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ")
    assert "\n" not in message


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="no such arena file"):
        load_arena(str(tmp_path / "nothing.toml"))
    with pytest.raises(ValueError, match="cannot read arena file"):
        load_arena(tmp_path / "nothing.toml")


def test_generated_arenas_properties():
    w = load_arena("warehouse20")
    assert w.bounds == (0, 0, 50, 50)
    assert (w.n_robots, w.n_obstacles) == (20, 30)
    for p, q in itertools.combinations(w.inflated, 2):
        assert p.distance(q) >= generate_arenas.MIN_GAP
    assert box(*w.bounds).difference(w.blocked).geom_type == "Polygon"  # connected
    c = load_arena("crossing10")
    assert c.n_robots == 10
    np.testing.assert_allclose(c.starts + c.targets, 20.0, atol=2e-3)  # antipodal on a circle


def test_generator_is_deterministic_and_matches_shipped(tmp_path):
    written = generate_arenas.main(["--out", str(tmp_path)])
    names = [p.stem for p in written]
    assert names == list(generate_arenas.GENERATED)
    assert {"crossing10", "warehouse20", "warehouse_swap20", "warehouse_swap50"} <= set(names)
    assert {"warehouse_cross50", "warehouse_swap100", "ring_swap6"} <= set(names)
    assert set(names) <= set(list_arenas())
    for p in written:
        text = p.read_text()
        assert text.startswith(
            f"# {p.stem}: generated by `python -m problems.generate_arenas`; do not edit by hand."
        )
        assert text == (ARENA_DIR / p.name).read_text()


def test_scripts_are_not_in_the_package():
    import problems

    package = Path(problems.__file__).parent
    for name in ("generate_arenas", "reference_table"):
        assert not (package / f"{name}.py").exists()
        assert (SCRIPTS / f"{name}.py").is_file()


def test_reference_table(capsys):
    table = load_script("reference_table")
    rows = table.rows()
    assert [r[:2] for r in rows[:2]] == [("case1", 0), ("case1", 1)]
    for _, _, straight, r01, r0, paper in rows:
        assert straight <= r0 + 1e-9 <= r01 + 2e-9 and paper > 0
    table.main()
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("| arena | robot (paper #) |") and len(out) == 2 + len(rows)


# --- loose input (issue 9 item 11): real numbers, and the key and type found ----------------
@pytest.mark.parametrize(
    ("old", "new", "match"),
    [
        ("bounds = [0, 0, 10, 10]", "bounds = ['0', '0', '10', '10']", "bounds .*got str '0'"),
        ("bounds = [0, 0, 10, 10]", "bounds = [0, 0, 10, true]", "bounds .*got bool True"),
        ("bounds = [0, 0, 10, 10]", "bounds = [0, 0, 1e300, 10]", r"bounds must lie within"),
        (
            "bounds = [0, 0, 10, 10]",
            "bounds = [0, 0, 10, 10]\nrobot_radius = '0.1'",
            "robot_radius must be a finite number >= 0, got '0.1'",
        ),
        (
            "bounds = [0, 0, 10, 10]",
            "bounds = [0, 0, 10, 10]\nrobot_radius = true",
            "robot_radius must be a finite number >= 0, got True",
        ),
        (
            "bounds = [0, 0, 10, 10]",
            "bounds = [0, 0, 10, 10]\nclearance = '0'",
            "clearance must be a finite number >= 0, got '0'",
        ),
        (
            "bounds = [0, 0, 10, 10]",
            "bounds = [0, 0, 10, 10]\nrobot_radius = 1e308",
            r"robot_radius must be at most the diagonal of the bounds \(14.1421\), got 1e\+308",
        ),
        (
            "start = [1, 1]",
            "start = ['1', 1]",
            "robot 0: start and target must be numbers, got str",
        ),
        ("target = [9, 9]", "target = [9, false]", "robot 0: .* got bool False"),
        ("[4, 4], [6, 4]", "['4', 4], [6, 4]", "obstacle 0: vertices must be numbers, got str '4'"),
        (
            "bounds = [0, 0, 10, 10]",
            "bounds = [0, 0, 10, 10]\n[metadata]\nobjectives = 'length'",
            "metadata.objectives must be a list of strings, got str 'length'",
        ),
        (
            "bounds = [0, 0, 10, 10]",
            "bounds = [0, 0, 10, 10]\n[metadata]\nobjectives = ['length', 2]",
            "metadata.objectives must be a list of strings",
        ),
        (
            "bounds = [0, 0, 10, 10]",
            "bounds = [0, 0, 10, 10]\n[metadata]\ntiming = 1",
            "metadata.timing must be a string, got int 1",
        ),
    ],
)
def test_loose_input_is_rejected_naming_key_and_type(tmp_path, old, new, match):
    good = GOOD
    assert old in good
    text = good.replace(old, new, 1)
    if "[metadata]" in new:  # the table must come after the top-level keys
        head, meta = new.split("\n", 1)
        text = good.replace(old, head, 1) + meta + "\n"
    path = tmp_path / "case.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        load_arena(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "\n" not in message


def test_objectives_list_is_kept(tmp_path):
    path = tmp_path / "ok.toml"
    path.write_text(GOOD + "[metadata]\nobjectives = ['length', 'makespan']\ntiming = 'waits'\n")
    a = load_arena(path)
    assert a.metadata["objectives"] == ["length", "makespan"]
    assert a.metadata["timing"] == "waits"


def test_two_robots_on_one_start_rejected_at_load(tmp_path):
    path = tmp_path / "same.toml"
    path.write_text(GOOD + "[[robots]]\nstart = [1, 1]\ntarget = [9, 1]\n")
    with pytest.raises(ValueError, match=r"robots 0 and 1: starts \(1, 1\) and \(1, 1\)"):
        load_arena(path)
