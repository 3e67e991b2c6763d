"""Pairwise comparison of the values of one parameter within each group of cells.

The rules of coordinator/analysis/compare.cc (CompareBy, CompareVerdict), generalised from λ to
any key `by`: the cells are grouped by their grid values other than `by` (groups in first
appearance order), and within each group every pair a < b of the values of `by` is tested
by Welch's t-test of mean(b) − mean(a) on one number per done job.
"""

import math
from typing import Any, Dict, List, NamedTuple, Tuple

from . import stats as _stats

# Significance level of the verdicts (two-sided), as kCompareAlpha.
ALPHA = 0.05


class Pair(NamedTuple):
    """One pair of values of `by` within one group."""
    cell: Dict[str, Any]  # the group's grid values other than `by`
    members: List[Dict[str, Any]]  # the parameters of the group's jobs (both sides)
    value_a: Any  # value_a < value_b
    value_b: Any
    a: _stats.Summary
    b: _stats.Summary
    welch: _stats.Welch
    better: Any  # value_a or value_b when significantly better; None otherwise
    verdict: str


def short_number(v) -> str:
    """Returns v as `dpw-coordinator` prints a value in text ("%.4g"; ints and strings as is)."""
    if isinstance(v, float):
        return "%.4g" % v
    return str(v)


def _signed(v: float) -> str:
    return "%+.4g" % v


def _p_text(p: float) -> str:
    return "p<0.001" if p < 0.001 else "p=%.2g" % p


def label_of(by: str) -> str:
    """Returns the name of `by` in verdicts: λ for lambda (as the CLI), else the key."""
    return "λ" if by == "lambda" else by


def verdict(label: str, value_a, value_b, a: _stats.Summary, b: _stats.Summary,
            w: _stats.Welch, better) -> str:
    """Returns the verdict line of one comparison, the text of CompareVerdict."""
    la = label + "=" + short_number(value_a)
    lb = label + "=" + short_number(value_b)
    if not w.valid:
        return (f"too few seeds to test ({a.n} and {b.n} values; need at least 2 each)")
    ci = "%.4g" % w.ci95
    if better is None:
        return (f"no significant difference ({lb} − {la}: {_signed(w.diff)} ± {ci}, "
                f"{_p_text(w.p)})")
    b_better = better == value_b
    head = f"{lb} better than {la}" if b_better else f"{la} better than {lb}"
    return f"{head} (diff {_signed(w.diff if b_better else -w.diff)} ± {ci}, {_p_text(w.p)})"


def _levels(values: List[Any]) -> List[Any]:
    """The CLI's order of a key's values (KeyLevels): first appearance in membership
    order, sorted ascending when every value is a number."""
    levels: List[Any] = []
    for v in values:
        if v not in levels:
            levels.append(v)
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in levels):
        levels.sort()
    return levels


def compare(values: List[Tuple[Dict[str, Any], Dict[str, Any], float]], by: str) -> List[Pair]:
    """Returns every pair of values of `by` in every group of `values`, which are (cell,
    params, value) per done job in membership order; jobs without a value or without `by`
    are left out. Empty when no group has two values of `by`."""
    groups: List[Tuple[Dict[str, Any], Dict[Any, List[float]], List[Dict[str, Any]]]] = []
    seen: List[Any] = []
    for cell, params, value in values:
        kv = params.get(by, cell.get(by))
        if kv is not None and not (isinstance(kv, float) and math.isnan(kv)):
            seen.append(kv)
    rank = {repr(v): i for i, v in enumerate(_levels(seen))}
    for cell, params, value in values:
        key_value = params.get(by, cell.get(by))
        if value is None or key_value is None or (isinstance(value, float) and math.isnan(value)):
            continue
        if isinstance(key_value, float) and math.isnan(key_value):
            continue
        key = {k: v for k, v in cell.items() if k != by}
        for g in groups:
            if g[0] == key:
                break
        else:
            g = (key, {}, [])
            groups.append(g)
        g[1].setdefault(key_value, []).append(value)
        g[2].append(params)
    label = label_of(by)
    out = []
    for key, by_value, members in groups:
        ordered = sorted(by_value, key=lambda v: rank[repr(v)])
        for i, va in enumerate(ordered):
            for vb in ordered[i + 1:]:
                a = _stats.summarize(by_value[va])
                b = _stats.summarize(by_value[vb])
                w = _stats.welch_test(a, b)
                better = None
                if w.valid and w.p < ALPHA and w.diff != 0.0:
                    better = vb if w.diff > 0 else va
                out.append(Pair(key, members, va, vb, a, b, w, better,
                                verdict(label, va, vb, a, b, w, better)))
    return out
