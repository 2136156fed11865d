"""Front end: AST spans, error rendering, the checker's hints, the formatter, registry."""

from __future__ import annotations

import pytest

from abilities.registry import REGISTRY, Ability, AbilityRegistry, parse_signature
from pl_lang import ast as A
from pl_lang.checker import Checker
from pl_lang.errors import PLCheckError, PLSyntaxError
from pl_lang.formatter import format_source, scan_comments
from pl_lang.loader import load_source
from pl_lang.parser import parse


def test_every_node_has_a_span_in_its_file() -> None:
    mod = parse('let target = part_assembly_pose("A") * translate(z: -60 mm)\n', "f.pl")
    let = mod.items[0]
    assert isinstance(let, A.Let)
    assert let.span == A.Span("f.pl", 1, 1, 1, 60)
    mul = let.value
    assert isinstance(mul, A.Binary) and mul.op == "*"
    assert (mul.span.line, mul.span.column) == (1, 14)
    call = mul.right
    assert isinstance(call, A.Call) and call.func == "translate"
    kw = call.kwargs[0]
    assert kw.name == "z" and kw.span.column == 50
    num = kw.value
    assert isinstance(num, A.Unary) and isinstance(num.operand, A.Num)
    assert num.operand.magnitude == 60 and num.operand.unit == "mm"
    assert num.operand.value == pytest.approx(0.06)


def test_ast_is_frozen_and_equality_ignores_spans() -> None:
    a = parse("print(1 + 2)\n", "a.pl")
    b = parse("\n\nprint( 1+2 )\n", "b.pl")
    assert a.items == b.items
    with pytest.raises(AttributeError):
        a.items[0].span = A.NO_SPAN  # type: ignore[misc]


def test_syntax_error_renders_line_and_caret() -> None:
    with pytest.raises(PLSyntaxError) as ei:
        parse("let x = 1\nlet y = (2 *\n", "s.pl")
    text = ei.value.render()
    lines = text.splitlines()
    assert lines[0] == "s.pl:2:13: syntax error: unexpected end of line"
    assert lines[1] == "    let y = (2 *"
    assert lines[2] == "    " + " " * 12 + "^"
    assert lines[3].startswith("expected: ")


def test_unknown_ability_hint_lists_what_is_available() -> None:
    unit = load_source("proc move_to(robot: str) {\n}\nexecute_trajectroy(\"r\", [])\n", "h.pl")
    errors = Checker(unit).run()
    assert len(errors) == 1
    e = errors[0]
    assert e.message == "unknown proc or ability 'execute_trajectroy'; did you mean 'execute_trajectory'?"
    assert e.hint is not None and "available abilities: db_get," in e.hint and "available procs: move_to" in e.hint


def test_checker_collects_several_errors_in_order() -> None:
    unit = load_source("let a = 1\na = 2\nbreak\nprint(zz)\n", "m.pl")
    errors = Checker(unit).run()
    assert [(e.line, type(e)) for e in errors] == [(2, PLCheckError), (3, PLCheckError), (4, PLCheckError)]


def test_formatter_keeps_comments_and_blank_lines() -> None:
    src = (
        "# header\n"
        "let a = 1   # trailing\n"
        "\n"
        "proc f(x: int) -> int {\n"
        "    # inside\n"
        "    return x*2\n"
        "}\n"
        "print(f(a))\n"
    )
    out = format_source(src)
    assert out == (
        "# header\n"
        "let a = 1  # trailing\n"
        "\n"
        "proc f(x: int) -> int {\n"
        "    # inside\n"
        "    return x * 2\n"
        "}\n"
        "\n"
        "print(f(a))\n"
    )
    assert format_source(out) == out


@pytest.mark.parametrize("src", [
    "print((1 + 2) * 3, 1 + 2 * 3, -(1 + 2), not (true or false), (1 - 2) - 3, 1 - (2 - 3))\n",
    "let x = [1, 2][0]\nlet r = {a: {b: 1}}.a.b\nlet p = (pose() * pose()).x\n",
    'step "a" {\n    parallel {\n        branch "x" {\n            print("\\"q\\"\\n")\n        }\n        branch {\n        }\n    }\n}\n',
    "let big = 1e300\nlet small = 2.5e-07\nlet u = 1.5 deg\n",
])
def test_format_round_trip(src: str) -> None:
    out = format_source(src)
    assert parse(out).items == parse(src).items
    assert format_source(out) == out


def test_comment_scanner_ignores_hashes_in_strings() -> None:
    cs = scan_comments('print("# no")  # yes\n  # own\n')
    assert [(c.line, c.text, c.own_line) for c in cs] == [(1, "# yes", False), (2, "# own", True)]


def test_registry_declares_the_paper_abilities() -> None:
    for name in ("get_cell_state", "plan_trajectory", "plan_linear", "execute_trajectory", "get_robot_pose",
                 "gripper_close", "gripper_open", "screwdriver_pick", "screwdriver_drive", "jig_part_pose",
                 "spawn_part", "part_assembly_pose", "fastener_info", "fastener_pose", "get_transform",
                 "sim_load_cell", "sim_render", "db_publish", "db_get"):
        a = REGISTRY[name]
        assert a.doc and a.service
    assert REGISTRY["plan_trajectory"].signature() == "plan_trajectory(state: state, robot: str, target: pose) -> trajectory"
    assert REGISTRY["jig_part_pose"].service == "jig_controller"


def test_registry_extension_and_validation() -> None:
    reg = AbilityRegistry()
    reg.register(Ability("wait", "robot_controller", parse_signature("seconds: float = 1.0"), "none", "Wait [s]."))
    assert reg["wait"].params[0].default == 1.0
    with pytest.raises(ValueError, match="already declared"):
        reg.register(reg["wait"])
    with pytest.raises(ValueError, match="unknown service"):
        reg.register(Ability("x", "kitchen", (), "none", ""))
    with pytest.raises(ValueError, match="unknown PL type"):
        parse_signature("a: quaternion")
    with pytest.raises(KeyError, match="did you mean 'wait'"):
        reg["wiat"]
    unit = load_source("wait(seconds: 2)\nwait(2, 3)\n", "r.pl")
    errors = Checker(unit, reg).run()
    assert [e.line for e in errors] == [2]
    assert "takes 1 argument, got 2" in errors[0].message


def test_short_repr_abbreviates_long_values_for_logs() -> None:
    from pl_lang.types import short_repr

    assert short_repr(list(range(10))) == "[0, 1, 2, 3, ... 6 more]"
    assert short_repr({"a": 1, "b": "x"}) == '{a: 1, b: "x"}'
    assert short_repr([[0.5] * 6] * 500, width=40) == "[[0.5, 0.5, 0.5, 0.5, ... 2 more], [0..."
    assert len(short_repr([list(range(100))] * 100)) <= 160
