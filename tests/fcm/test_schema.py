"""JSON Schema export (`python -m fcm schema`, `aaplan schema`) and the examples against it."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from fcm_fixtures import EXAMPLE, edit, run_cli

from fcm.schema import schemas

KINDS = {"design", "recipes", "tooling", "cell", "sequence", "bop", "report"}
EXAMPLE_FILES = {"design_v1.json": "design", "design_v2.json": "design", "recipes.json": "recipes",
                 "tooling.json": "tooling", "cell.json": "cell"}

VALIDATE = """
import json, sys
from pathlib import Path
import jsonschema
out = {}
for schema_file, data_file in json.loads(sys.argv[1]):
    schema = json.loads(Path(schema_file).read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(json.loads(Path(data_file).read_text())), key=str)
    out[data_file] = [e.json_path + ": " + e.message for e in errors]
print(json.dumps(out))
"""


def _python_with_jsonschema() -> str | None:
    """This interpreter if it has jsonschema, else a system python3 that has it."""
    candidates = [sys.executable, shutil.which("python3"), "/usr/bin/python3"]
    for exe in candidates:
        if exe and Path(exe).exists():
            probe = subprocess.run([exe, "-c", "import jsonschema"], capture_output=True, check=False)
            if probe.returncode == 0:
                return exe
    return None


def validate(pairs: list[tuple[Path, Path]]) -> dict[str, list[str]]:
    exe = _python_with_jsonschema()
    if exe is None:
        pytest.skip("jsonschema is installed neither in this venv nor in a system python3")
    arg = json.dumps([[str(s), str(d)] for s, d in pairs])
    proc = subprocess.run([exe, "-c", VALIDATE, arg], capture_output=True, text=True, check=True)
    result: dict[str, list[str]] = json.loads(proc.stdout)
    return result


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("schemas")
    proc = run_cli("schema", "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert sorted(Path(line).name for line in proc.stdout.split()) == sorted(f"{k}.schema.json" for k in KINDS)
    return out


def _load(folder: Path, kind: str) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((folder / f"{kind}.schema.json").read_text())
    return data


def test_export_writes_one_schema_per_kind(exported: Path) -> None:
    assert {p.name for p in exported.iterdir()} == {f"{k}.schema.json" for k in KINDS}
    for kind in KINDS:
        s = _load(exported, kind)
        assert s["$schema"] == "https://json-schema.org/draft/2020-12/schema"
        assert s["$id"] == f"auto-assembly/fcm/{kind}.schema.json"
        assert s["type"] == "object"
        assert s["properties"]["kind"]["const"] == kind
        assert s["additionalProperties"] is False  # unknown fields are errors
        assert s == schemas()[kind]


def test_design_schema_has_the_fixed_fields(exported: Path) -> None:
    s = _load(exported, "design")
    defs = s["$defs"]
    part = defs["Part"]
    assert {"id", "mesh", "pose"} <= set(part["properties"])
    assert set(part["required"]) >= {"id", "mesh"}
    pose = defs["Pose"]["properties"]
    assert len(pose["position"]["prefixItems"]) == 3
    assert len(pose["quaternion"]["prefixItems"]) == 4
    assert defs["Joint"]["properties"]["parts"]["maxItems"] == 2
    assert {"id", "joint", "pose", "model"} <= set(defs["Fastener"]["required"])
    assert s["properties"]["units"]["enum"] == ["m", "cm", "mm"]


def test_print_one_kind_matches_the_file(exported: Path) -> None:
    proc = run_cli("schema", "cell")
    assert proc.returncode == 0
    assert json.loads(proc.stdout) == _load(exported, "cell")


def test_unknown_kind_is_exit_2() -> None:
    proc = run_cli("schema", "assembly")
    assert proc.returncode == 2
    assert proc.stderr.strip() == "error: unknown kind 'assembly'; kinds are: " + ", ".join(schemas())
    assert "Traceback" not in proc.stderr


def test_aaplan_schema_writes_the_same_files(exported: Path, tmp_path: Path) -> None:
    proc = run_cli("schema", "-o", tmp_path / "a", module="planning.cli")
    assert proc.returncode == 0, proc.stderr
    for kind in KINDS:
        assert (tmp_path / "a" / f"{kind}.schema.json").read_text() == (exported / f"{kind}.schema.json").read_text()
    script = Path(sys.executable).parent / "aaplan"
    if script.exists():  # the console script of the installed project
        proc = subprocess.run([str(script), "schema", "-o", str(tmp_path / "b")], capture_output=True, text=True, check=False)
        assert proc.returncode == 0, proc.stderr
        assert sorted(p.name for p in (tmp_path / "b").iterdir()) == sorted(f"{k}.schema.json" for k in KINDS)


def test_examples_validate_against_the_exported_schemas(exported: Path) -> None:
    result = validate([(exported / f"{kind}.schema.json", EXAMPLE / name) for name, kind in EXAMPLE_FILES.items()])
    assert result == {str(EXAMPLE / name): [] for name in EXAMPLE_FILES}


def test_schema_rejects_what_the_loader_rejects(exported: Path, example_copy: Path) -> None:
    def add_field(d: dict[str, Any]) -> None:
        d["parts"][1]["colour"] = "red"

    def drop_mesh(d: dict[str, Any]) -> None:
        del d["parts"][0]["mesh"]

    def wrong_type(d: dict[str, Any]) -> None:
        d["robots"][0]["base"]["position"] = "0 0 0"

    a = edit(example_copy / "design_v2.json", add_field, example_copy / "a.json")
    b = edit(example_copy / "design_v2.json", drop_mesh, example_copy / "b.json")
    c = edit(example_copy / "cell.json", wrong_type, example_copy / "c.json")
    result = validate([(exported / "design.schema.json", a), (exported / "design.schema.json", b),
                       (exported / "cell.schema.json", c)])
    assert len(result[str(a)]) == 1 and "colour" in result[str(a)][0] and result[str(a)][0].startswith("$.parts[1]")
    assert len(result[str(b)]) == 1 and "'mesh' is a required property" in result[str(b)][0]
    assert result[str(c)] and all(e.startswith("$.robots[0].base.position") for e in result[str(c)])


def test_every_json_example_in_docs_fcm_md_validates() -> None:
    import re

    from fcm.loaders import KINDS as MODELS

    text = (EXAMPLE.parents[1] / "docs" / "fcm.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```json\n(.*?)```", text, re.S)
    seen = set()
    for block in blocks:
        data = json.loads(block)
        MODELS[data["kind"]].model_validate(data)
        seen.add(data["kind"])
    assert seen == KINDS  # one example per file kind
