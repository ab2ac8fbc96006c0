"""``DIR/summary.md`` and ``DIR/convergence.png`` from a benchmark directory.

Per problem and algorithm: runs, median and interquartile range (75th - 25th percentile) of HV,
median IGD+ (where an analytic front exists), median seconds, and a two-sided Wilcoxon rank-sum
test (``scipy.stats.mannwhitneyu``, which is the rank-sum test with the tie correction) of the
algorithm's HV against the baseline (``amoabc`` if present, else the first algorithm): ``+``
significantly higher median HV than the baseline at the 5 % level, ``-`` significantly lower,
``=`` no significant difference (with a note when so few runs can never reach the 5 % level,
:func:`smallest_p`), ``n/a`` fewer than two runs on a side.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from .formatting import NA, fmt
from .store import RunsFile, atomic_write_text

BASELINE = "amoabc"
ALPHA = 0.05


def _float(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


#: HVs closer than this, relative to the larger absolute HV, are tied (float noise of equal fronts).
HV_TIE_RTOL = 1e-9


def rank_sum(x: np.ndarray, y: np.ndarray) -> float:
    """Two-sided Wilcoxon rank-sum (Mann-Whitney U) p-value.

    NaN for fewer than 2 runs on a side or a non-finite value (shown as ``n/a``).

    Values are first rounded to ``HV_TIE_RTOL`` of the largest magnitude, so runs that reach the
    same front up to float rounding (e.g. every run at the exact shortest paths) are ties.
    """
    from scipy.stats import mannwhitneyu

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))) or len(x) < 2 or len(y) < 2:
        return float("nan")
    scale = float(np.max(np.abs(np.concatenate([x, y])))) or 1.0
    digits = int(round(-math.log10(HV_TIE_RTOL)))
    x, y = np.round(np.asarray(x) / scale, digits), np.round(np.asarray(y) / scale, digits)
    if np.all(x == x[0]) and np.all(y == y[0]) and x[0] == y[0]:
        return 1.0
    return float(mannwhitneyu(x, y, alternative="two-sided").pvalue)


def _median(values: np.ndarray) -> float:
    """Median of the finite values; NaN when there is none."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return float(np.median(values)) if len(values) else float("nan")


def collect(out: Path) -> dict:
    """``{problem: {algorithm: {"hv": array, "igd_plus": array, "seconds": array, ...}}}``."""
    data: dict = {}
    for r in RunsFile(out / "runs.csv").rows():
        d = data.setdefault(r["problem"], {}).setdefault(
            r["algorithm"], {"hv": [], "igd_plus": [], "seconds": [], "n_eval": [], "seed": []}
        )
        for k in ("hv", "igd_plus", "seconds", "n_eval"):
            d[k].append(_float(r[k]))
        d["seed"].append(int(r["seed"]))
    for algos in data.values():
        for d in algos.values():
            for k in list(d):
                d[k] = np.asarray(d[k], dtype=float)
    return data


def smallest_p(n_x: int, n_y: int) -> float:
    """The smallest p-value :func:`rank_sum` can give for ``n_x`` and ``n_y`` runs.

    Complete separation of the two samples, either all distinct (scipy's exact test) or each
    sample tied within itself (the normal approximation with the tie correction, whose variance
    is then smallest). With 2 runs a side it is 0.19: such a test can never say ``+`` or ``-``.

    Examples
    --------
    >>> round(smallest_p(2, 2), 2), smallest_p(11, 11) < 0.05
    (0.19, True)
    """
    distinct = rank_sum(np.arange(n_x, dtype=float), n_x + np.arange(n_y, dtype=float))
    tied = rank_sum(np.ones(n_x), np.full(n_y, 2.0))
    return float(np.nanmin([distinct, tied]))


def _test_cell(hv: np.ndarray, base_hv: np.ndarray, median: float) -> str:
    """The test column: ``+``/``-``/``=`` and the p-value, or :data:`NA`."""
    pval = rank_sum(hv, base_hv)
    if not (math.isfinite(pval) and math.isfinite(median)):
        return NA
    if pval < ALPHA:
        return f"{'+' if median > np.median(base_hv) else '-'} ({pval:.3g})"
    if smallest_p(len(hv), len(base_hv)) >= ALPHA:
        return f"= ({pval:.3g}; {len(hv)} vs {len(base_hv)} runs can never reach p < {ALPHA})"
    return f"= ({pval:.3g})"


def table(data: dict, problems: list[str], algorithms: list[str]) -> str:
    """The markdown summary tables, one per problem."""
    lines = []
    for p in problems:
        algos = data.get(p, {})
        order = [a for a in algorithms if a in algos] + sorted(set(algos) - set(algorithms))
        if not order:
            continue
        base = BASELINE if BASELINE in algos else order[0]
        lines += [
            f"### {p}",
            "",
            f"| algorithm | runs | median HV | IQR HV | vs {base} (p) | median IGD+ "
            "| median n_eval | median s |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for a in order:
            d = algos[a]
            hv = d["hv"]
            q25, med, q75 = np.percentile(hv, [25, 50, 75]) if len(hv) else [np.nan] * 3
            test = "baseline" if a == base else _test_cell(hv, algos[base]["hv"], med)
            lines.append(
                f"| {a} | {len(hv)} | {fmt(med, '.6g')} | {fmt(q75 - q25, '.3g')} | {test} "
                f"| {fmt(_median(d['igd_plus']))} | {fmt(_median(d['n_eval']), '.0f')} "
                f"| {fmt(_median(d['seconds']), '.2f')} |"
            )
        lines.append("")
    return "\n".join(lines)


def _normalisation(entry: dict) -> str:
    """`` normalised by ideal [...] and nadir [...]`` for an entry that has them, else ``""``."""
    if entry.get("ideal") is None or entry.get("nadir") is None:
        return ""
    ideal, nadir = ([round(v, 6) for v in entry[k]] for k in ("ideal", "nadir"))
    return f", HV normalised by ideal {ideal} and nadir {nadir}"


def box_counts(out: Path, problem: str, algos: dict, ref_point) -> tuple[int, int, int, int]:
    """``(runs, runs with no front point inside the reference box, points, points outside)``.

    Read from ``DIR/fronts``; a point counts as inside when it is strictly below the reference
    point in every objective (only those add to the hypervolume).
    """
    from .store import read_front

    ref = np.asarray(ref_point, dtype=float)
    runs = empty = points = outside = 0
    for a, d in algos.items():
        for seed in d["seed"]:
            path = out / "fronts" / f"{problem}__{a}__{int(seed)}.csv"
            try:
                _, F = read_front(path)
            except (OSError, UnicodeDecodeError, ValueError, IndexError, csv.Error):
                continue
            if F.shape[1] != len(ref):
                continue
            inside = np.all(np.isfinite(F), axis=1) & np.all(F < ref, axis=1)
            runs += 1
            empty += int(not inside.any())
            points += len(F)
            outside += int((~inside).sum())
    return runs, empty, points, outside


def box_warnings(out: Path, data: dict, refs: dict, problems: list[str]) -> list[str]:
    """Markdown lines warning of runs and front points outside each problem's reference box."""
    lines = []
    for p in problems:
        if p not in refs or p not in data:
            continue
        runs, empty, points, outside = box_counts(out, p, data[p], refs[p]["ref_point"])
        if empty == runs and runs > 0:
            lines.append(
                f"- **warning** {p}: none of the {runs} runs has a front point inside the "
                "reference box, so every HV is 0 and the table says nothing about this problem"
            )
        elif empty:
            lines.append(
                f"- **warning** {p}: {empty} of {runs} runs have no front point inside the "
                f"reference box (HV 0); {outside} of {points} front points lie outside it"
            )
        elif outside:
            lines.append(
                f"- note {p}: {outside} of {points} front points lie outside the reference box "
                "and do not count towards HV"
            )
    return lines


def convergence(out: Path, problems: list[str], algorithms: list[str]) -> dict:
    """``{problem: {algorithm: (checkpoints, median HV)}}`` from ``DIR/history/*.csv``."""
    curves: dict = {}
    done = {(r["problem"], r["algorithm"], r["seed"]) for r in RunsFile(out / "runs.csv").rows()}
    for p, a, s in sorted(done):
        path = out / "history" / f"{p}__{a}__{s}.csv"
        if not path.exists():
            continue
        try:
            with open(path, encoding="utf-8", newline="") as fh:
                rows = [(int(r["checkpoint"]), float(r["hv"])) for r in csv.DictReader(fh)]
        except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError, csv.Error):
            continue  # an unreadable history only leaves the run out of the plot
        rows = [(c, h) for c, h in rows if math.isfinite(h)]
        curves.setdefault(p, {}).setdefault(a, []).append(dict(rows))
    result: dict = {}
    for p, algos in curves.items():
        for a, runs in algos.items():
            grid = sorted(set().union(*[set(r) for r in runs]))
            med = [float(np.median([r[c] for r in runs if c in r])) for c in grid]
            result.setdefault(p, {})[a] = (np.array(grid), np.array(med))
    return result


#: A panel whose median HVs all lie within this fraction of their size is drawn flat: its
#: differences are float noise of the same front, not progress.
FLAT_RTOL = 1e-6


def _panel(ax, curves: dict, colors: dict, title: str) -> None:
    """One problem's median HV curves, without an axis offset; flat when only noise varies."""
    ys = []
    for a, color in colors.items():
        if a not in curves:
            continue
        x, y = curves[a]
        ax.plot(x, y, marker=".", lw=1.2, label=a, color=color)
        ys.append(np.asarray(y, dtype=float))
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("evaluations", fontsize=8)
    ax.set_ylabel("median HV", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.ticklabel_format(useOffset=False)  # no "1e-9 + 1.606e2" offset on flat curves
    ax.grid(alpha=0.3)
    y = np.concatenate(ys) if ys else np.zeros(0)
    y = y[np.isfinite(y)]
    if len(y):
        lo, hi = float(y.min()), float(y.max())
        size = max(abs(lo), abs(hi))
        if hi - lo <= FLAT_RTOL * size:
            pad = 1e-3 * size if size > 0 else 1.0
            ax.set_ylim(lo - pad, hi + pad)


def convergence_figure(curves: dict, problems: list[str], algorithms: list[str]):
    """Median HV against evaluations, one panel per problem and one legend below them all.

    Returns
    -------
    matplotlib.figure.Figure or None
        None when no problem has a curve.
    """
    problems = [p for p in problems if p in curves]
    if not problems:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(problems)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(
        rows, cols, figsize=(2.6 * cols, 2.2 * rows + 0.5), squeeze=False, layout="constrained"
    )
    found = {a for p in problems for a in curves[p]}
    names = [a for a in algorithms if a in found] + sorted(found - set(algorithms))
    colors = {a: f"C{i % 10}" for i, a in enumerate(names)}  # the same colour in every panel
    for ax, p in zip(axes.flat, problems, strict=False):
        _panel(ax, curves[p], colors, p)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    handles = {}
    for ax in axes.flat[:n]:
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(label, h)
    fig.legend(
        [handles[a] for a in names], names, loc="outside lower center",
        ncol=min(len(names), 4), fontsize=7, frameon=False,
    )  # fmt: skip
    return fig


def plot_convergence(curves: dict, problems: list[str], algorithms: list[str], path: Path) -> bool:
    """Write :func:`convergence_figure` to ``path``; False when there is nothing to plot."""
    fig = convergence_figure(curves, problems, algorithms)
    if fig is None:
        return False
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=150)
    plt.close(fig)
    return True


def _json(path: Path) -> dict:
    """A JSON object from ``path``; ``{}`` when absent; a CliError when unreadable."""
    from .errors import CliError

    if not path.exists():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CliError(f"{path} is not valid JSON: {exc}".splitlines()[0]) from None
    return data if isinstance(data, dict) else {}


def write_summary(
    out, problems: list[str] | None = None, algorithms: list[str] | None = None
) -> str:
    """Write ``summary.md`` (and ``convergence.png``) for a benchmark directory; return the text.

    Parameters
    ----------
    out : path
        The benchmark directory.
    problems, algorithms : list of str, optional
        Order of the tables (default: as found in ``runs.csv``).
    """
    out = Path(out)
    data = collect(out)
    problems = problems or list(data)
    algorithms = algorithms or sorted({a for d in data.values() for a in d})
    refs = _json(out / "reference.json")
    budget = ""
    cfg = _json(out / "bench.json")
    if "n_eval" in cfg:
        budget = f", budget {cfg['n_eval']} evaluations"
        if "sampling" in cfg:
            budget += f", initial population on arenas: {cfg['sampling']}"
    head = [
        "# Benchmark summary",
        "",
        f"Directory `{out}`{budget}. HV: `pymoo.indicators.hv.HV` against the reference point "
        "of `reference.json` (fixed before any run, the same for every algorithm); IQR is the "
        "75th minus the 25th percentile; the test column is a two-sided Wilcoxon rank-sum test "
        f"of HV against {BASELINE} (or the first algorithm without it; `+`/`-`: "
        f"significantly higher/lower median at p < {ALPHA}, "
        "`=`: no significant difference, with a note when so few runs can never reach "
        f"p < {ALPHA}). Fronts of MOEA/D on constrained problems are its "
        "penalised runs re-evaluated on the original problem, feasible solutions only. "
        "`n_eval` is the evaluations a run actually used: AMOABC trims its last batch to the "
        "budget, pymoo's algorithms finish their last generation (at most one "
        "generation more).",
        "",
    ]
    for p in problems:
        if p in refs:
            head.append(
                f"- {p}: reference point {[round(v, 6) for v in refs[p]['ref_point']]}"
                f"{_normalisation(refs[p])} ({refs[p]['rule']})"
            )
    warnings = box_warnings(out, data, refs, problems)
    if warnings:
        head += ["", *warnings]
    head += ["", ""]
    text = "\n".join(head) + table(data, problems, algorithms)
    curves = convergence(out, problems, algorithms)
    if plot_convergence(curves, problems, algorithms, out / "convergence.png"):
        text += "\n![median HV against evaluations](convergence.png)\n"
    atomic_write_text(out / "summary.md", text)
    return text
