"""`plc`: the PL compiler driver. Minimal version: `plc fmt FILE` and `plc --check FILE.pl`.

(The linking of a BOP with operation templates, `plc BOP -o assembly.pl`, is added by the
compiler issue; keep these two entry points.)"""

from __future__ import annotations

import sys

from pl_lang.cli_check import check_main
from pl_lang.cli_fmt import fmt_main

USAGE = "usage: plc fmt FILE... [--write|--check] | plc --check FILE.pl..."


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] == "fmt":
        return fmt_main(args[1:])
    if args and args[0] == "--check" and len(args) > 1:
        return check_main(args[1:])
    print(USAGE, file=sys.stderr)
    return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
