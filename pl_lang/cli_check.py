"""`plc --check FILE.pl`: parse and check a PL program (with its imports) without running
it. Prints nothing and exits 0 if it is valid; else prints every error (file:line:col,
the source line and a caret) and exits 2."""

from __future__ import annotations

import sys

from pl_lang.checker import Checker
from pl_lang.errors import PLError
from pl_lang.loader import load_file


def check_main(files: list[str]) -> int:
    status = 0
    for name in files:
        try:
            unit = load_file(name)
        except (OSError, UnicodeDecodeError) as e:
            print(f"{name}: cannot read: {e}", file=sys.stderr)
            status = 2
            continue
        except PLError as e:
            print(e.render(), file=sys.stderr)
            status = 2
            continue
        errors = Checker(unit).run()
        for err in errors:
            print(err.render(), file=sys.stderr)
        if errors:
            status = 2
    return status
