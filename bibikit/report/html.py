"""The report's HTML page: a title, a facts list, a metrics table and the figures.

The page is self-contained apart from the PNG files next to it, which it references by
relative name, so the report folder can be moved or zipped as a whole.
"""

from __future__ import annotations

from collections.abc import Sequence
from html import escape

_STYLE = (
    "body{font-family:sans-serif;max-width:1050px;margin:2em auto;color:#222}"
    "table{border-collapse:collapse;margin:1em 0}"
    "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
    "th{background:#f3f3f3}img{max-width:100%;margin:0.5em 0}"
)


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """An HTML table with escaped cells."""
    head = "".join(f"<th>{escape(cell)}</th>" for cell in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{escape(cell)}</td>" for cell in row) + "</tr>" for row in rows
    )
    return f"<table><tr>{head}</tr>{body}</table>"


def page(
    title: str,
    facts: Sequence[tuple[str, str]],
    tables: Sequence[str],
    figures: Sequence[tuple[str, str]],
) -> str:
    """The whole page.

    Args:
        title: the page title (the experiment's name).
        facts: (label, value) lines shown under the title.
        tables: HTML tables, as :func:`table` makes them.
        figures: (file name relative to the page, caption) of every figure.
    """
    fact_items = "".join(
        f"<li><b>{escape(label)}</b>: {escape(value)}</li>" for label, value in facts
    )
    figure_items = "".join(
        f'<figure><img src="{escape(name)}" alt="{escape(caption)}">'
        f"<figcaption>{escape(caption)}</figcaption></figure>"
        for name, caption in figures
    )
    return (
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">"
        f"<title>{escape(title)}</title><style>{_STYLE}</style></head><body>"
        f"<h1>{escape(title)}</h1><ul>{fact_items}</ul>{''.join(tables)}{figure_items}"
        "</body></html>\n"
    )
