"""`aaplan schema [KIND] [-o DIR]`: the JSON Schema of FCM file kinds."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    p: argparse.ArgumentParser = sub.add_parser("schema", help="print or write the JSON Schema of FCM file kinds")
    p.add_argument("kind", nargs="?", help="design, recipes, tooling, cell, sequence, bop or report")
    p.add_argument("-o", "--out", type=Path, help="folder to write <kind>.schema.json into")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fcm.__main__ import run_schema

    return run_schema(args.kind, args.out)
