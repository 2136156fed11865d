"""The AND/OR graph of a sequence analysis as SVG, drawn like the paper's figure.

Parts are squares (bottom row), sub-assemblies circles with their label (rows by size, the
product on top). Each way of splitting a sub-assembly into two is a small dot below it, with
lines to the two children; green when both orders (either child placed first) are feasible,
orange when only one is, red dashed when neither is (grey without a feasibility check).
Hovering shows the members (`<title>`). Readable up to about ten parts.
"""

from __future__ import annotations

from html import escape
from typing import TYPE_CHECKING

import networkx as nx

if TYPE_CHECKING:
    from planning.analysis import SequenceAnalysis

ROW_GAP = 110.0
COL_GAP = 64.0
MARGIN = 40.0
RADIUS = 17.0


LEGEND_MAX = 90
"""Sub-assemblies listed in the legend column at most (beyond, members are in tooltips only)."""


def _members(mask: int) -> list[int]:
    return [i for i in range(mask.bit_length()) if mask >> i & 1]


def part_order(graph: nx.Graph) -> list[str]:
    """Parts in liaison order (depth-first from the first part of least degree), so that
    chains draw as a row without crossings."""
    start = min(graph.nodes, key=lambda n: (graph.degree[n], list(graph.nodes).index(n)))
    return list(nx.dfs_preorder_nodes(graph, start))


def and_or_svg(result: SequenceAnalysis) -> str:
    """SVG text of `result`'s AND/OR graph."""
    g = result.and_or
    nodes = g.nodes() + [1 << i for i in range(len(g.parts))]
    sizes = sorted({m.bit_count() for m in nodes}, reverse=True)
    rank = {g.parts.index(p): k for k, p in enumerate(part_order(g.graph))}

    def where(m: int) -> tuple[float, list[int]]:
        r = sorted(rank[i] for i in _members(m))
        return sum(r) / len(r), r

    rows = {s: sorted((m for m in nodes if m.bit_count() == s), key=where) for s in sizes}
    graph_w = max(max(len(r) for r in rows.values()) * COL_GAP + 2 * MARGIN, 420.0)
    subs = [m for m in g.nodes()]
    legend_rows = len(subs) if len(subs) <= LEGEND_MAX else 0
    legend_w = 0.0
    if legend_rows:
        longest = max(len(g.token(m)) + 2 + len(", ".join(g.set_of(m))) for m in subs)
        legend_w = 20 + 6.2 * longest
    width = graph_w + legend_w
    height = max((len(sizes) - 1) * ROW_GAP + 2 * MARGIN + 2 * RADIUS + 30, MARGIN + 40 + 13 * legend_rows)
    pos: dict[int, tuple[float, float]] = {}
    for k, s in enumerate(sizes):
        row = rows[s]
        span = (len(row) - 1) * COL_GAP
        for i, m in enumerate(row):
            pos[m] = (graph_w / 2 - span / 2 + i * COL_GAP, MARGIN + RADIUS + 10 + k * ROW_GAP)
    out: list[str] = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
        f'viewBox="0 0 {width:.0f} {height:.0f}" font-family="sans-serif">',
        '<rect width="100%" height="100%" fill="white"/>',
        f'<text x="{MARGIN / 2:.0f}" y="20" font-size="13">{escape(result.design.name)}: {result.count} sequences'
        + ("" if result.feasible_count is None or not result.feasibility_checked
           else f", {result.feasible_count} feasible") + "</text>",
    ]
    checked = bool(result.results)
    stroke = 1.2 if len(g.and_edges()) <= 60 else 0.6
    for m in g.nodes():
        seen: set[frozenset[int]] = set()
        px, py = pos[m]
        for b, c in g.splits(m):
            key = frozenset((b, c))
            if key in seen:
                continue
            seen.add(key)
            oks = [result.results[p].feasible for p in ((b, c), (c, b)) if p in result.results]
            if not checked:
                colour, dash = "#888888", ""
            elif len(oks) == 2 and all(oks):
                colour, dash = "#2e8b57", ""
            elif any(oks):
                colour, dash = "#e69500", ""
            else:
                colour, dash = "#cc2222", ' stroke-dasharray="4 3"'
            (bx, by), (cx, cy) = pos[b], pos[c]
            dx = px + 0.3 * ((bx + cx) / 2 - px)
            dy = py + RADIUS + 0.28 * (min(by, cy) - py - RADIUS)
            title = f"{g.token(m)} = {g.token(b)} + {g.token(c)}"
            out.append(f'<g stroke="{colour}" stroke-width="{stroke}" fill="none"{dash}><title>{escape(title)}</title>'
                       f'<line x1="{px:.1f}" y1="{py + RADIUS:.1f}" x2="{dx:.1f}" y2="{dy:.1f}"/>'
                       f'<line x1="{dx:.1f}" y1="{dy:.1f}" x2="{bx:.1f}" y2="{by - RADIUS:.1f}"/>'
                       f'<line x1="{dx:.1f}" y1="{dy:.1f}" x2="{cx:.1f}" y2="{cy - RADIUS:.1f}"/></g>')
            out.append(f'<circle cx="{dx:.1f}" cy="{dy:.1f}" r="3" fill="{colour}"/>')
    for m, (x, y) in pos.items():
        names = sorted(g.set_of(m), key=g.parts.index)
        tip = escape(f"{g.token(m)}: {', '.join(names)}")
        if m.bit_count() == 1:
            out.append(f'<g><title>{tip}</title><rect x="{x - RADIUS:.1f}" y="{y - RADIUS:.1f}" width="{2 * RADIUS:.0f}" '
                       f'height="{2 * RADIUS:.0f}" fill="#dde8f8" stroke="#224488" stroke-width="1.5"/>')
        else:
            out.append(f'<g><title>{tip}</title><circle cx="{x:.1f}" cy="{y:.1f}" r="{RADIUS:.0f}" fill="#fff4d6" '
                       f'stroke="#886600" stroke-width="1.5"/>')
        token = g.token(m)
        size = 13 if len(token) <= 3 else 10
        out.append(f'<text x="{x:.1f}" y="{y + 4.5:.1f}" font-size="{size}" text-anchor="middle">{escape(token)}</text></g>')
    for k, m in enumerate(subs[:legend_rows]):
        names = sorted(g.set_of(m), key=g.parts.index)
        out.append(f'<text x="{graph_w + 10:.0f}" y="{MARGIN + 10 + 13 * k:.0f}" font-size="10" fill="#333">'
                   f'<tspan font-weight="bold">{escape(g.token(m))}</tspan> = {escape(", ".join(names))}</text>')
    legend = [("#2e8b57", "both orders feasible"), ("#e69500", "one order feasible"), ("#cc2222", "infeasible")]
    if not checked:
        legend = [("#888888", "not checked")]
    ly = height - 12
    lx = MARGIN / 2
    for colour, text in legend:
        out.append(f'<circle cx="{lx:.0f}" cy="{ly - 4:.0f}" r="3" fill="{colour}"/>'
                   f'<text x="{lx + 7:.0f}" y="{ly:.0f}" font-size="10">{text}</text>')
        lx += 8 + 6 * len(text) + 16
    out.append("</svg>")
    return "\n".join(out) + "\n"
