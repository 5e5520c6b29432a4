"""Paper-style text tables: per-object tables by category (supplement) and the summary (Table 1)."""

from __future__ import annotations

from dexgrasp_agents.benchmark.results import BenchmarkResult

OBJECTS_PER_ROW = 5
"""Object columns per table row, as the paper's novel-object table wraps its 13 objects; the
last row also carries Overall and Success % (as all three of the paper's supplement tables)."""


def _grid(rows: list[list[str]]) -> str:
    widths = [
        max(len(r[i]) for r in rows if i < len(r)) for i in range(max(map(len, rows)))
    ]
    lines = [
        "| " + " | ".join(c.ljust(widths[i]) for i, c in enumerate(r)) + " |"
        for r in rows
    ]
    rule = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    return "\n".join([lines[0], rule, *lines[1:]])


def _frac(ok: int, n: int) -> str:
    return f"{ok}/{n}"


def _pct(ok: int, n: int) -> str:
    return f"{100.0 * ok / n:.1f}" if n else "-"


def category_table(result: BenchmarkResult, category: str) -> str:
    """Successes/trials per object of ``category``, then Overall and Success % (supplement style)."""
    names = [n for n in result.objects() if result.counts(n, category)[1]]
    cells = [
        (n.replace("_", " ").capitalize(), _frac(*result.counts(n))) for n in names
    ]
    ok, total = result.counts(category=category)
    chunks = [
        cells[i : i + OBJECTS_PER_ROW] for i in range(0, len(cells), OBJECTS_PER_ROW)
    ]
    chunks[-1] = chunks[-1] + [
        ("Overall", _frac(ok, total)),
        ("Success %", _pct(ok, total)),
    ]
    blocks = []
    for chunk in chunks:
        blocks.append(
            _grid(
                [["", *[c[0] for c in chunk]], [result.planner, *[c[1] for c in chunk]]]
            )
        )
    title = f"{category.capitalize()} objects grasp statistics ({result.protocol})"
    return title + "\n" + "\n".join(blocks)


def summary_table(result: BenchmarkResult) -> str:
    """Table 1 style: per category and overall, ``k/n`` and percent."""
    header, row = ["Category (object count)"], [result.planner]
    for cat in result.categories():
        count = len({t.object for t in result.trials if t.category == cat})
        ok, n = result.counts(category=cat)
        header += [f"{cat.capitalize()} ({count})", ""]
        row += [_frac(ok, n), _pct(ok, n) + "%"]
    ok, n = result.counts()
    header += [f"Overall ({len(result.objects())})", ""]
    row += [_frac(ok, n), _pct(ok, n) + "%"]
    return "Object grasping statistics\n" + _grid([header, row])


def format_report(result: BenchmarkResult) -> str:
    """Every category table followed by the summary, as printed by ``dexgrasp-bench``."""
    parts = [category_table(result, c) for c in result.categories()]
    out = "\n\n".join([*parts, summary_table(result)])
    bad = result.diverged()
    if bad:
        listed = ", ".join(f"{t.object}#{t.trial}" for t in bad)
        out += f"\n\n{len(bad)} diverged trial(s) left out of every count: {listed}"
    return out


__all__ = ["category_table", "format_report", "summary_table"]
