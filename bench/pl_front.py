"""PL front-end throughput: parse + AST + check of a large generated program, next to raw
Lark LALR parsing (the same grammar, parse tree only) of the same text in the same run.

    python bench/pl_front.py [--json] [--procs N]

Goal: ours (parse + AST + check) at least half the throughput of raw Lark.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

from pl_lang.checker import Checker  # noqa: E402
from pl_lang.loader import Unit  # noqa: E402
from pl_lang.parser import grammar_parser, parse  # noqa: E402

TEMPLATE = '''
# operation template {i}
operation place_{i}(robot: str, gripper: str, part: str, grasp: pose, speed: float = 0.5) {{
    let target = part_assembly_pose(part) * grasp
    let above = target * translate(z: -60 mm)
    let state = get_cell_state()
    var tries = 0
    while tries < 3 {{
        tries += 1
        if tries == 2 and speed > 0.1 {{
            continue
        }} elif tries > 5 {{
            break
        }}
    }}
    for w in [above, target, above] {{
        execute_trajectory(robot, plan_linear(state, robot, w))
    }}
    let info = {{part: part, z: above.z, list: [1, 2.5, "x", true, none]}}
    try {{
        gripper_open(gripper, part)
    }} recover (e) {{
        fail "release failed: " + e.message
    }}
    assert len(info.list) == 5, "five"
    return info
}}
'''

PROGRAM = '''
program "bench" {{
{steps}
}}
'''


def generate(procs: int) -> str:
    body = "".join(TEMPLATE.format(i=i) for i in range(procs))
    steps = "\n".join(
        f'    step "op{i}" {{\n        place_{i}(robot: "ur_left", gripper: "g", part: "P{i}", grasp: pose())\n    }}'
        for i in range(procs))
    return body + PROGRAM.format(steps=steps)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--procs", type=int, default=400)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    text = generate(args.procs)
    lines = text.count("\n")
    raw = grammar_parser()
    parse(text, "<warmup>")

    def time_raw() -> float:
        t = time.perf_counter()
        raw.parse(text)
        return time.perf_counter() - t

    def time_ours() -> float:
        t = time.perf_counter()
        mod = parse(text, "<bench>")
        errors = Checker(Unit((mod,))).run()
        dt = time.perf_counter() - t
        if errors:
            raise SystemExit(f"generated program does not check: {errors[0]}")
        return dt

    raw_s, ours_s = float("inf"), float("inf")
    for _ in range(args.repeat):  # interleaved, best of
        raw_s = min(raw_s, time_raw())
        ours_s = min(ours_s, time_ours())
    metrics = {
        "lines": float(lines),
        "bytes": float(len(text)),
        "ours_lines_per_s": lines / ours_s,
        "ratio_to_raw_lark": raw_s / ours_s,
    }
    anchors = {"raw_lark_lalr_lines_per_s": lines / raw_s}
    goals = {"ratio_to_raw_lark": ">= 0.5"}
    print(f"program: {lines} lines, {len(text)} bytes")
    print(f"raw Lark LALR parse:        {raw_s * 1e3:8.1f} ms  {lines / raw_s:12,.0f} lines/s")
    print(f"ours parse + AST + check:   {ours_s * 1e3:8.1f} ms  {lines / ours_s:12,.0f} lines/s")
    print(f"ratio ours / raw:           {raw_s / ours_s:8.2f}")
    if args.json:
        print(json.dumps({"name": "pl_front", "metrics": metrics, "anchors": anchors, "goals": goals}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
