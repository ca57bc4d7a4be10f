"""Rendering the report's blocks: the figures (matplotlib, via :mod:`beadpath.study.figures`),
Markdown and self-contained HTML (no extra dependency)."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from beadpath.study.report.sections import Block, Figure

__all__ = ["draw_figures", "to_html", "to_markdown"]


def _draw(fig: Figure, fig_dir: Path) -> list[Path]:
    from beadpath.study import figures, online_figures

    draw: dict[str, Any] = {
        "sweep": figures.sweep_figure,
        "case": figures.case_figure,
        "summary": figures.summary_figure,
        "example": figures.example_figure,
        "online_sweep": online_figures.online_sweep_figure,
        "online_ratio": online_figures.online_ratio_figure,
        "online_latency": online_figures.online_latency_figure,
    }
    return draw[fig.kind](stem=fig_dir / fig.name, **fig.args)


def draw_figures(blocks: list[Block], fig_dir: Path) -> list[Path]:
    """Draw every image block's figure into ``fig_dir`` (PNG and SVG); return the files."""
    fig_dir.mkdir(exist_ok=True)
    return [p for b in blocks if b[0] == "img" for p in _draw(b[3], fig_dir)]


def to_markdown(blocks: list[Block]) -> str:
    """The blocks as Markdown."""
    return _md(blocks)


def to_html(blocks: list[Block], title: str) -> str:
    """The blocks as one self-contained HTML page."""
    return _html(blocks, title)


def _md(blocks: list[Block]) -> str:
    out: list[str] = []
    for b in blocks:
        kind = b[0]
        if kind == "h":
            out.append("#" * b[1] + " " + b[2])
        elif kind == "p":
            out.append(b[1])
        elif kind == "ul":
            out.append("\n".join(f"- {x}" for x in b[1]))
        elif kind == "table":
            head, rows = b[1], b[2]
            lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            lines += ["| " + " | ".join(str(c).replace("|", "/") for c in r) + " |" for r in rows]
            out.append("\n".join(lines))
        elif kind == "img":
            out.append(f"![{b[2]}]({b[1]})\n\n*{b[2]}* ([SVG]({Path(b[1]).with_suffix('.svg').as_posix()}))")
    return "\n\n".join(out) + "\n"


def _inline(text: str) -> str:
    """Escape, then the two inline forms the report uses: `code` and **bold**."""
    t = html.escape(text)
    parts = t.split("`")
    t = "".join(f"<code>{p}</code>" if i % 2 else p for i, p in enumerate(parts))
    parts = t.split("**")
    return "".join(f"<strong>{p}</strong>" if i % 2 else p for i, p in enumerate(parts))


def _html(blocks: list[Block], title: str) -> str:
    body: list[str] = []
    for b in blocks:
        kind = b[0]
        if kind == "h":
            body.append(f"<h{b[1]}>{_inline(b[2])}</h{b[1]}>")
        elif kind == "p":
            body.append(f"<p>{_inline(b[1])}</p>")
        elif kind == "ul":
            body.append("<ul>" + "".join(f"<li>{_inline(x)}</li>" for x in b[1]) + "</ul>")
        elif kind == "table":
            head = "".join(f"<th>{_inline(h)}</th>" for h in b[1])
            rows = "".join("<tr>" + "".join(f"<td>{_inline(str(c))}</td>" for c in r) + "</tr>" for r in b[2])
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif kind == "img":
            body.append(
                f'<figure><img src="{html.escape(b[1])}" alt="{html.escape(b[2])}">'
                f"<figcaption>{_inline(b[2])}</figcaption></figure>"
            )
    style = (
        "body{font-family:sans-serif;max-width:1200px;margin:2em auto;line-height:1.4}"
        "table{border-collapse:collapse;margin:1em 0;font-size:0.85em}"
        "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}th{background:#eee}"
        "img{max-width:100%}figcaption{font-style:italic;font-size:0.9em}"
    )
    return (
        f"<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    )
