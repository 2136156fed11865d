"""The paper's experiment, end to end, on examples/paper_profiles.

Stages: check the input files; sequences of design v1 (8, all feasible); tool and cell
matching (only ABDC passes) and the BOP; `plc` links the BOP into assembly.pl; `plvm` runs
it. Artefacts go to `out/paper_profiles/` (or `--out DIR`). Each stage is a real command
line call, as a user would type it; the script stops at the first stage that fails.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "paper_profiles"
BIN = Path(sys.executable).parent


def run(title: str, argv: list[str], ok_codes: tuple[int, ...] = (0,)) -> int:
    print(f"\n== {title}\n$ {' '.join(argv)}", flush=True)
    proc = subprocess.run(argv, cwd=ROOT, check=False)
    if proc.returncode not in ok_codes:
        print(f"demo: stage '{title}' failed with exit code {proc.returncode}", file=sys.stderr)
        raise SystemExit(proc.returncode)
    return proc.returncode


def tool(name: str) -> str:
    path = BIN / name
    return str(path) if path.exists() else (shutil.which(name) or name)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "paper_profiles")
    args = parser.parse_args()
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    py = sys.executable
    files = [str(EXAMPLE / f) for f in ("design_v1.json", "design_v2.json", "recipes.json", "tooling.json", "cell.json")]
    run("check the input files", [py, "-m", "fcm", "check", *files])
    for version in ("v1", "v2"):
        design = str(EXAMPLE / f"design_{version}.json")
        run(f"sequences of design {version}", [tool("aaplan"), "sequences", design, "--svg", str(out / f"sequences_{version}.svg")])
        bop = out / f"bop_{version}.json"
        run(f"tool and cell matching, BOP of design {version}",
            [tool("aaplan"), "plan", design, "--cell", str(EXAMPLE / "cell.json"), "--tooling", str(EXAMPLE / "tooling.json"), "-o", str(bop)])
        program = out / f"assembly_{version}.pl"
        run(f"compile the BOP of design {version}", [tool("plc"), str(bop), "-o", str(program)])
        run(f"run design {version} with the recording backend",
            [tool("plvm"), str(program), "--backend", "null", "--report", str(out / f"report_null_{version}.json")])
    print(f"\ndemo: artefacts in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
