"""``index.html``: every table, plot and image of a run on one page (relative links only)."""

from __future__ import annotations

from html import escape
from pathlib import Path

from dexgrasp_agents.benchmark.report.table import Table
from dexgrasp_agents.benchmark.results import BenchmarkResult

STYLE = ("body{font-family:sans-serif;margin:1.5em;max-width:1400px}"
         "table{border-collapse:collapse;margin:.5em 0;font-size:13px}"
         "td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}"
         "th{background:#eee}.warn{color:#a00}.note{color:#555;font-size:12px;max-width:1000px}"
         ".imgs{display:flex;flex-wrap:wrap;gap:8px}.imgs figure{margin:0;font-size:11px}"
         ".imgs img{width:220px}")


def table_html(t: Table) -> str:
    """A table with its heading, note and a link to its CSV."""
    head = "".join(f"<th>{escape(str(h))}</th>" for h in t.header)
    body = "".join("<tr>" + "".join(f"<td>{escape(str(c)).replace('**', '')}</td>" for c in r)
                   + "</tr>" for r in t.rows)
    return (f'<h3 id="{t.key}">{escape(t.title)}</h3><table><tr>{head}</tr>{body}</table>'
            f'<p class="note">{escape(t.note)} <a href="tables/{t.key}.csv">CSV</a></p>')


def _figure(src: str, caption: str) -> str:
    return (f'<figure><a href="{escape(src)}"><img src="{escape(src)}" alt="{escape(caption)}">'
            f"</a><figcaption>{escape(caption)}</figcaption></figure>")


def _videos(result: BenchmarkResult, image: str) -> list[str]:
    """The video files recorded next to a trial's image (mp4, or the gif fallback)."""
    stem = Path(image).with_suffix("")
    return [f"{stem}{ext}" for ext in (".mp4", ".gif")
            if result.out_dir is not None and (result.out_dir / f"{stem}{ext}").is_file()]


def _crash_warning(result: BenchmarkResult) -> list[str]:
    """The crashed trials' warning with the first traceback (nothing when none crashed)."""
    crashed = result.crashed()
    if not crashed:
        return []
    first = crashed[0]
    return [f'<p class="warn"><b>Warning: {len(crashed)} trial(s) crashed</b> (an exception that '
            "is not a DexGraspError: a bug, counted as failed and listed as 'crashed' in every "
            f"table). First: {escape(first.planner)}/{escape(first.object)}#{first.trial}: "
            f"{escape(first.error or '')}</p><pre>{escape(first.traceback or '')}</pre>"]


def write_index(result: BenchmarkResult, tables: list[Table], diversity: list[dict],
                path: Path) -> None:
    """Write the page: settings, tables, plots, diversity grids, the per-trial images, files."""
    s = result.settings
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>dexgrasp-bench</title>"
             f"<style>{STYLE}</style></head><body><h1>dexgrasp-bench report</h1>",
             f"<p>Planners: {escape(', '.join(result.planners()))}; protocol "
             f"<b>{escape(result.protocol)}</b>, physics <b>{escape(result.physics)}</b>, seed "
             f"{result.seed}, point cloud {escape(str(s.get('point_cloud')))}, trials "
             f"{escape(str(s.get('trials')))}, {len(result.trials)} trials "
             f"({s.get('resumed', 0)} resumed from files).</p>",
             *_crash_warning(result),
             "<p>" + " · ".join(f'<a href="#{t.key}">{escape(t.title)}</a>' for t in tables)
             + "</p>"]
    parts += [table_html(t) for t in tables]
    parts.append('<h2 id="plots">Plots</h2><div class="imgs">'
                 + _figure("success_per_set.png", "success per set (Table 1)")
                 + _figure("success_per_object.png", "success per object") + "</div>")
    parts.append('<h2 id="diversity">Diversity (Fig. 4)</h2>')
    for d in diversity:
        plural = "" if d["distinct"] == 1 else "s"
        parts.append(f"<p>{escape(d['planner'])} on {escape(d['object'])}: <b>{d['distinct']}"
                     f"</b> distinct grasp{plural} (contacts clustered at "
                     f"{d['radius_m'] * 100:.0f} cm) "
                     f"among {d['successes']} successes.</p>")
        if d.get("image"):
            parts.append(f'<div class="imgs">{_figure(d["image"], "distinct grasps")}</div>')
    parts.append('<h2 id="images">One rendered trial per object and planner</h2>')
    for p in result.planners():
        figs = [_figure(t.image, f"{t.object} #{t.trial}: {'success' if t.success else 'failure'}")
                for t in result.select(p) if t.image and t.trial == 0]
        parts.append(f"<h3>{escape(p)}</h3><div class='imgs'>{''.join(figs) or 'none'}</div>")
        videos = [v for t in result.select(p) if t.image and t.trial == 0
                  for v in _videos(result, t.image)]
        if videos:
            parts.append("<p>Videos: " + " · ".join(
                f'<a href="{escape(v)}">{escape(Path(v).stem)}</a>' for v in videos) + "</p>")
    files = ["report.md", "results.json", "trials.csv", "run.json"]
    parts.append("<h2>Files</h2><p>" + " · ".join(f'<a href="{f}">{f}</a>' for f in files)
                 + "</p></body></html>")
    path.write_text("\n".join(parts))


__all__ = ["table_html", "write_index"]
