"""Benchmark: `plc` linking and checking a generated 1,000-operation BOP.

The BOP repeats the paper's pattern (unload, pick and place on one robot, pick_screw and
fasten on the other, pick and pick_screw of a part on one level in parallel) with the
paper BOP's own parameters, for `--parts` parts (5 operations each). Measured, best of
`--repeat`, in this one run:

* `link_check_s`: `compiler.linker.link` end to end (templates, schedule, literals, the PL
  formatter, parse and check of the result) [s]; goal under 1 s;
* `format_s` and `check_s`: the formatter alone and parse + check alone of the same text;
* anchor `raw_lark_parse_s`: one bare Lark LALR parse of the output text (the floor any
  PL parse of it costs), measured side by side.

    python bench/plc.py [--parts 200] [--repeat 3] [--json]
"""

from __future__ import annotations

import argparse
import copy
import json
import time
from pathlib import Path
from typing import Any

from compiler.linker import check_program, link
from compiler.templates import TemplateSet
from fcm.bop import BOP
from fcm.loaders import load_bop
from pl_lang.formatter import format_source
from pl_lang.parser import grammar_parser

PAPER = Path(__file__).resolve().parents[1] / "tests" / "compiler" / "golden" / "paper_abdc.bop.json"


def generated_bop(parts: int) -> BOP:
    """A BOP of `5 * parts` operations in the paper's pattern."""
    paper = load_bop(PAPER)
    proto = {k: next(o for o in paper.operations if o.kind == k) for k in ("unload", "pick", "place", "pick_screw", "fasten")}
    ops: list[dict[str, Any]] = []

    def add(kind: str, oid: str, level: int, deps: list[str], part: str | None = None, fastener: str | None = None) -> None:
        op = copy.deepcopy(proto[kind].model_dump(mode="json"))
        op.update(id=oid, level=level, depends_on=deps, join=None)
        if part is not None:
            op["parts"] = [part]
            op["parameters"]["part"] = part
        if fastener is not None:
            op["fastener"] = fastener
            if kind == "fasten":
                op["parameters"]["fastener"] = fastener
        ops.append(op)

    for i in range(parts):
        add("unload", f"u{i}", 0, [], part=f"P{i}")
    for i in range(parts):
        base = 3 * i
        prev_place = [f"pl{i - 1}"] if i else []
        prev_fasten = [f"f{i - 1}"] if i else []
        add("pick", f"pk{i}", base + 1, [f"u{i}", *prev_place, *prev_fasten], part=f"P{i}")
        add("pick_screw", f"ps{i}", base + 1, prev_fasten, fastener=f"s{i}")
        add("place", f"pl{i}", base + 2, [f"pk{i}"], part=f"P{i}")
        add("fasten", f"f{i}", base + 3, [f"pl{i}", f"ps{i}"], fastener=f"s{i}")
    return BOP.model_validate({"kind": "bop", "name": f"generated {parts} parts", "design": "design.json",
                               "cell": "cell.json", "sequence": "generated", "operations": ops})


def _best(fn: Any, repeat: int) -> tuple[float, Any]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=200, help="parts (5 operations each; default 200)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    bop = generated_bop(args.parts)
    ts = TemplateSet()
    link(bop, ts)  # warm up: grammar, template parses
    link_s, linked = _best(lambda: link(bop, ts), args.repeat)
    text = linked.text
    format_s, _ = _best(lambda: format_source(text, "assembly.pl"), args.repeat)
    check_s, _ = _best(lambda: check_program(text, "assembly.pl"), args.repeat)
    raw = grammar_parser()
    raw_s, _ = _best(lambda: raw.parse(text), args.repeat)
    n_ops = len(bop.operations)
    metrics = {"operations": float(n_ops), "lines": float(text.count("\n")), "bytes": float(len(text)),
               "link_check_s": link_s, "format_s": format_s, "check_s": check_s,
               "operations_per_s": n_ops / link_s}
    anchors = {"raw_lark_parse_s": raw_s}
    goals = {"link_check_s": "< 1.0"}
    print(f"BOP: {n_ops} operations -> {metrics['lines']:.0f} lines, {len(text)} bytes")
    print(f"link + format + check:   {link_s * 1e3:8.1f} ms  ({n_ops / link_s:,.0f} operations/s)")
    print(f"  formatter alone:       {format_s * 1e3:8.1f} ms")
    print(f"  parse + check alone:   {check_s * 1e3:8.1f} ms")
    print(f"raw Lark LALR parse:     {raw_s * 1e3:8.1f} ms  (anchor)")
    if args.json:
        print(json.dumps({"name": "plc", "metrics": metrics, "anchors": anchors, "goals": goals}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
