"""A report table: a title, a header, rows and a note; written as Markdown, CSV and JSON."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class Table:
    """One table of the report.

    Attributes:
        key: file stem (``table1`` -> ``table1.csv``); title: its heading; header, rows: cells
            (strings or numbers); note: a paragraph printed under it (sources, units, caveats).
    """

    key: str
    title: str
    header: list[str]
    rows: list[list[object]] = field(default_factory=list)
    note: str = ""

    def markdown(self) -> str:
        """Heading, table and note as Markdown."""
        body = md_table(self.header, self.rows) if self.rows else "_(no data)_"
        return "\n\n".join(p for p in (f"### {self.title}", body, self.note) if p)

    def write_csv(self, path: Path) -> None:
        """Header and rows as CSV."""
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(self.header)
            writer.writerows(self.rows)

    def to_dict(self) -> dict:
        """JSON-ready: key, title, header, rows, note."""
        return {"key": self.key, "title": self.title, "header": self.header,
                "rows": self.rows, "note": self.note}


def md_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A GitHub Markdown table (columns padded to their width, so it also reads as text)."""
    cells = [[str(c) for c in header], *[[str(c) for c in r] for r in rows]]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    line = lambda r: "| " + " | ".join(c.ljust(w) for c, w in zip(r, widths)) + " |"  # noqa: E731
    rule = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    return "\n".join([line(cells[0]), rule, *map(line, cells[1:])])


__all__ = ["Table", "md_table"]
