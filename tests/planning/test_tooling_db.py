"""The tooling database: SQLite storage, JSON import/export, matching, `aaplan tooling`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import matching_fixtures as F

from fcm.errors import FCMError
from fcm.loaders import load_tooling
from fcm.pose import Pose
from fcm.tooling import Jig
from planning.cli import main
from planning.tooling_db import ToolingStore, axis_grasp, match, open_tooling


def test_store_add_list_show_remove(tmp_path: Path) -> None:
    with ToolingStore(tmp_path / "t.db") as store:
        store.import_database(F.tooling())
        assert [e.model for e in store.list("screwdriver")] == ["likratec_eh2_r1030a"]
        assert len(store.list()) == 9
        jig = store.show("jig_connector")
        assert isinstance(jig, Jig) and jig.holds == [F.CONNECTOR]
        with pytest.raises(FCMError, match="already exists"):
            store.add(jig)
        store.add(Jig(model="jig_connector", holds=[F.CONNECTOR, "A+B"]), replace=True)
        assert store.show("jig_connector").holds == [F.CONNECTOR, "A+B"]  # type: ignore[union-attr]
        store.remove("jig_connector")
        with pytest.raises(FCMError, match="no tooling model 'jig_connector'"):
            store.show("jig_connector")
        assert len(store.list()) == 8


def test_json_round_trip_and_open_either_form(tmp_path: Path) -> None:
    src = tmp_path / "tooling.json"
    src.write_text(F.tooling().model_dump_json())
    db_path = tmp_path / "tooling.db"
    with ToolingStore(db_path) as store:
        assert store.import_json(src) == 9
        store.export_json(tmp_path / "out.json")
    a = load_tooling(tmp_path / "out.json")
    b = open_tooling(db_path)
    assert a.model_dump() == b.model_dump()
    # sorted by model inside each kind; the same entries as the source
    assert sorted(j.model for j in a.jigs) == sorted(j.model for j in F.tooling().jigs)
    assert open_tooling(src).model_dump() == F.tooling().model_dump()
    assert open_tooling(db_path).source == db_path.resolve()


def test_match_names_every_kind() -> None:
    found = match(F.tooling(), F.CONNECTOR)
    assert found["gripper"] == ["robotiq_2f85"]
    assert found["jig"] == ["jig_connector", "jig_connector_asm"]
    screws = match(F.tooling(), "M5x10")
    assert screws["screwdriver"] == ["likratec_eh2_r1030a"] and screws["screw_feeder"] == ["feeder_m5"]
    assert match(F.tooling(), "M6x12") == {"gripper": [], "jig": [], "screwdriver": [], "screw_feeder": []}


def test_axis_grasp_points_tcp_z_along_joint_axis_in_part_frame() -> None:
    d = F.design()
    d.parts[1].pose = Pose.from_xyz_rpy(0.2, 0.0, 0.02, rz=1.5707963267948966)
    g = axis_grasp(d, d.parts[1])
    assert g is not None
    z_part = g.rotation()[:, 2]
    z_assembly = d.parts[1].pose.rotation() @ z_part
    assert z_assembly == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    d.joints[0].axis = None
    d.joints[1].axis = None
    assert axis_grasp(d, d.parts[1]) is None


def test_not_a_sqlite_file_is_one_line_error(tmp_path: Path) -> None:
    bad = tmp_path / "x.db"
    bad.write_text("hello")
    with pytest.raises(FCMError, match="not a SQLite tooling database"):
        ToolingStore(bad)


def test_cli_import_list_match_add_export(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "tooling.json"
    src.write_text(F.tooling().model_dump_json())
    db = tmp_path / "t.db"
    assert main(["tooling", "--db", str(db), "import", str(src)]) == 0
    assert main(["tooling", "--db", str(db), "--json", "match", F.PROFILE_C]) == 0
    out = capsys.readouterr().out.strip().splitlines()[-1]
    assert json.loads(out)["jig"] == ["jig_profile_l100", "jig_profile_l100_asm"]
    entry = tmp_path / "jig.json"
    entry.write_text(json.dumps({"model": "jig_ab", "holds": ["A+B"], "price": 900}))
    assert main(["tooling", "--db", str(db), "add", "jig", str(entry)]) == 0
    assert main(["tooling", "--db", str(db), "--json", "list", "--kind", "jig"]) == 0
    listed = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert "jig_ab" in [e["model"] for e in listed] and all(e["kind"] == "jig" for e in listed)
    assert main(["tooling", "--db", str(db), "export", str(tmp_path / "e.json")]) == 0
    assert "jig_ab" in [j.model for j in load_tooling(tmp_path / "e.json").jigs]
    capsys.readouterr()
    # list/show/match also read the JSON form
    assert main(["tooling", "--db", str(src), "show", "feeder_m5"]) == 0
    assert json.loads(capsys.readouterr().out)["kind"] == "screw_feeder"


def test_cli_bad_entry_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    entry = tmp_path / "g.json"
    entry.write_text(json.dumps({"model": "g1", "serves": "not-a-list"}))
    assert main(["tooling", "--db", str(tmp_path / "t.db"), "add", "gripper", str(entry)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "g.json: serves:" in err
    assert main(["tooling", "--db", str(tmp_path / "missing.db"), "list"]) == 2
    assert "missing.db: file not found" in capsys.readouterr().err
