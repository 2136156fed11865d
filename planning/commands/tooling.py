"""`aaplan tooling add|list|show|match|remove|import|export`: the SQLite tooling database.

`--db` names the SQLite file (default `tooling.db`). `add KIND FILE` adds one entry (a JSON
object, or a list of them) of a kind: gripper, jig, screwdriver or screw_feeder. `import`
and `export` move the whole database from and to FCM JSON (`fcm.tooling.ToolingDatabase`).
`list`, `show` and `match` read either storage.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from fcm.errors import FCMError
from fcm.loaders import read_json, validate
from planning.tooling_db import (
    DEFAULT_DB,
    KIND_CLASS,
    ToolingStore,
    is_sqlite,
    kind_of,
    match,
    open_tooling,
)


def register(sub: Any) -> None:
    p: argparse.ArgumentParser = sub.add_parser("tooling", help="the tooling database: add, list, show, match, remove, import, export")
    p.add_argument("--db", type=Path, default=DEFAULT_DB, help="SQLite tooling database (default tooling.db); list/show/match also read FCM JSON")
    p.add_argument("--json", action="store_true", help="print JSON")
    s = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    a = s.add_parser("add", help="add entries of one kind from a JSON file")
    a.add_argument("kind", choices=sorted(KIND_CLASS))
    a.add_argument("file", type=Path, help="JSON object (or list of objects) of that kind")
    a.add_argument("--replace", action="store_true", help="overwrite an existing model")
    ls = s.add_parser("list", help="list entries")
    ls.add_argument("--kind", choices=sorted(KIND_CLASS))
    sh = s.add_parser("show", help="print one entry")
    sh.add_argument("model")
    sh.add_argument("--kind", choices=sorted(KIND_CLASS))
    m = s.add_parser("match", help="tooling that serves a part, sub-assembly ('A+B') or screw model")
    m.add_argument("model")
    rm = s.add_parser("remove", help="remove one entry")
    rm.add_argument("model")
    rm.add_argument("--kind", choices=sorted(KIND_CLASS))
    im = s.add_parser("import", help="add every entry of an FCM tooling JSON file")
    im.add_argument("file", type=Path)
    im.add_argument("--replace", action="store_true")
    ex = s.add_parser("export", help="write the database as FCM tooling JSON")
    ex.add_argument("file", type=Path)
    p.set_defaults(func=run)


def _summary(entry: Any) -> str:
    kind = kind_of(entry)
    what = {"gripper": lambda e: f"serves {', '.join(e.serves)}", "jig": lambda e: f"holds {', '.join(e.holds)}",
            "screwdriver": lambda e: f"screws {', '.join(e.screw_models)}, holder {e.holder}",
            "screw_feeder": lambda e: f"screws {', '.join(e.screw_models)}, holder {e.holder}"}[kind](entry)
    return f"{kind:<12} {entry.model:<28} {what}  ({entry.price:g} EUR)"


def run(args: argparse.Namespace) -> int:
    if args.action in ("list", "show", "match") and args.db.exists() and not is_sqlite(args.db):
        return _read_only(args)
    if args.action in ("list", "show", "match", "remove", "export") and not args.db.exists():
        raise FCMError(args.db, "", "file not found (create it with `aaplan tooling import` or `add`)")
    with ToolingStore(args.db) as store:
        if args.action == "add":
            data = read_json(args.file)
            items = data if isinstance(data, list) else [data]
            cls = KIND_CLASS[args.kind]
            entries = [validate(args.file, item, cls) if not isinstance(data, list)
                       else _validate_item(args.file, k, item, cls) for k, item in enumerate(items)]
            for e in entries:
                store.add(e, replace=args.replace)  # type: ignore[arg-type]
            print(f"added {len(entries)} {args.kind} entr{'y' if len(entries) == 1 else 'ies'} to {args.db}")
        elif args.action == "import":
            n = store.import_json(args.file, replace=args.replace)
            print(f"imported {n} entries from {args.file} into {args.db}")
        elif args.action == "export":
            store.export_json(args.file)
            print(f"exported {len(store.list())} entries to {args.file}")
        elif args.action == "remove":
            e = store.remove(args.model, args.kind)
            print(f"removed {kind_of(e)} {e.model}")
        elif args.action == "list":
            _print_list(store.list(args.kind), args.json)
        elif args.action == "show":
            print(json.dumps({"kind": kind_of(e := store.show(args.model, args.kind)), **e.model_dump(mode="json")}, indent=2))
        else:
            _print_match(args.model, store.match(args.model), args.json)
    return 0


def _validate_item(file: Path, k: int, item: Any, cls: type) -> Any:
    try:
        return validate(file, item, cls)
    except FCMError as exc:
        raise FCMError(file, f"[{k}]" + ("." + exc.place if exc.place != "(top level)" else ""), exc.message) from None


def _read_only(args: argparse.Namespace) -> int:
    db = open_tooling(args.db)
    entries = [e for f in ("grippers", "jigs", "screwdrivers", "screw_feeders") for e in getattr(db, f)]
    if args.action == "list":
        _print_list([e for e in entries if args.kind is None or kind_of(e) == args.kind], args.json)
    elif args.action == "show":
        hits = [e for e in entries if e.model == args.model and (args.kind is None or kind_of(e) == args.kind)]
        if len(hits) != 1:
            raise FCMError(args.db, "", f"{'no' if not hits else 'more than one'} tooling model '{args.model}'; "
                                        f"models are: {', '.join(e.model for e in entries) or 'none'}")
        print(json.dumps({"kind": kind_of(hits[0]), **hits[0].model_dump(mode="json")}, indent=2))
    else:
        _print_match(args.model, match(db, args.model), args.json)
    return 0


def _print_list(entries: list[Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps([{"kind": kind_of(e), **e.model_dump(mode="json")} for e in entries]))
        return
    for e in entries:
        print(_summary(e))


def _print_match(model: str, found: dict[str, list[str]], as_json: bool) -> None:
    if as_json:
        print(json.dumps({"model": model, **found}))
        return
    for kind, models in found.items():
        print(f"{kind:<12} {', '.join(models) or '-'}")
