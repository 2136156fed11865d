"""PL bytecode: opcodes, code objects, the linked executable and a disassembler.

An instruction is a pair `(opcode, arg)`; `arg` is an int, a constant value or a small
tuple, as documented per opcode. Each `Code` keeps a span per instruction (starlark-go's
pc→position table), so run-time errors point at the source.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

from pl_lang.ast import Span
from pl_lang.types import value_repr

BYTECODE_VERSION = 1
"""Bumped whenever opcodes or their arguments change meaning."""


FAST_TYPES: dict[str, tuple[type, ...]] = {
    "int": (int,), "float": (float, int), "number": (float, int), "bool": (bool,), "str": (str,),
    "list": (list,), "trajectory": (list,), "record": (dict,), "state": (dict,), "none": (type(None),),
}
"""Python types that surely fit a PL type (`is_instance` decides the rest: poses, opaque values)."""

class Op(IntEnum):
    """Opcodes; the comment gives the stack effect ( before -- after ) and the arg."""

    LOAD_CONST = 0      # ( -- v )                 arg: the constant value
    LOAD_LOCAL = 1      # ( -- v )                 arg: slot
    STORE_LOCAL = 2     # ( v -- )                 arg: slot
    LOAD_GLOBAL = 3     # ( -- v )                 arg: (slot, name)
    STORE_GLOBAL = 4    # ( v -- )                 arg: slot
    POP = 5             # ( v -- )
    ADD = 6             # ( a b -- a+b )
    SUB = 7             # ( a b -- a-b )
    MUL = 8             # ( a b -- a*b )           numbers, or pose composition
    DIV = 9             # ( a b -- a/b )
    MOD = 10            # ( a b -- a%b )
    NEG = 11            # ( a -- -a )
    NOT = 12            # ( b -- not b )
    EQ = 13             # ( a b -- a==b )
    NE = 14             # ( a b -- a!=b )
    LT = 15             # ( a b -- a<b )
    LE = 16             # ( a b -- a<=b )
    GT = 17             # ( a b -- a>b )
    GE = 18             # ( a b -- a>=b )
    JUMP = 19           # ( -- )                   arg: target pc
    JUMP_IF_FALSE = 20  # ( b -- )                 arg: target pc; b must be bool
    BUILD_LIST = 23     # ( v1..vn -- list )       arg: n
    BUILD_RECORD = 24   # ( v1..vn -- record )     arg: tuple of field names
    INDEX = 25          # ( obj i -- obj[i] )
    FIELD = 26          # ( obj -- obj.name )      arg: name
    GET_ITER = 27       # ( list -- iterator )
    FOR_ITER = 28       # ( it -- it v | )         arg: exit pc (iterator popped at exit)
    CALL = 29           # ( a1..an -- result )     arg: (proc index, n)
    CALL_BUILTIN = 30   # ( a1..an -- result )     arg: (Builtin, n)
    CALL_ABILITY = 31   # ( a1..an -- result )     arg: (Ability, n); suspends the task
    RETURN = 32         # ( v -- )                 returns v to the caller
    CHECK_TYPE = 33     # ( -- )                   arg: (slot, type, param name, FAST_TYPES[type])
    STEP_BEGIN = 34     # ( name -- )              arg: pc after the step's end; opens a step block
    STEP_END = 35       # ( -- )                   closes the innermost step (completed)
    TRY_BEGIN = 36      # ( -- )                   arg: handler pc; the handler starts with ( -- err )
    TRY_END = 37        # ( -- )                   pops the innermost try block
    FAIL = 38           # ( msg -- )               raises a PL error
    ASSERT = 39         # ( cond msg -- )          raises if cond is false
    PARALLEL = 40       # ( -- )                   arg: (branch start pcs, names, join pc)
    BRANCH_END = 41     # ( -- )                   ends the current branch task
    HALT = 42           # ( -- )                   ends the program
    CHECK_VALUE = 43    # ( v -- v )               arg: (type, what the value is, FAST_TYPES[type])
    RETRY_CHECK = 44    # ( err -- )               arg: (attempts-left slot, codes slot or -1): retry or re-raise
    BACKOFF = 45        # ( -- )                   arg: delay slot; waits it [s] in backend time, doubles it
    TIMEOUT_BEGIN = 46  # ( limit -- )             opens a timeout block: deadline = now + limit [s]
    TIMEOUT_END = 47    # ( -- )                   closes it; raises if the deadline passed
    SYNC = 48           # ( name -- )              waits for the sibling branches (barrier)
    SET_UNDO = 49       # ( -- )                   arg: undo pc of the innermost (just opened) step
    UNDO_END = 50       # ( -- )                   re-raises the error of the step whose undo ran


@dataclass
class Code:
    """One compiled proc, operation or the module body.

    `instrs[i]` has source position `spans[i]`; `nlocals` is the frame size (params first).
    """

    name: str
    kind: str
    file: str
    nparams: int = 0
    nlocals: int = 0
    instrs: list[tuple[int, Any]] = field(default_factory=list)
    spans: list[Span] = field(default_factory=list)
    fast: list[tuple[int, Any]] | None = field(default=None, repr=False, compare=False)
    """The interpreter's fused copy of `instrs` (`vm.quicken`), made when first run."""

    def emit(self, op: Op, arg: Any, span: Span) -> int:
        self.fast = None
        self.instrs.append((int(op), arg))
        self.spans.append(span)
        return len(self.instrs) - 1

    def patch(self, pc: int, arg: Any) -> None:
        op, _ = self.instrs[pc]
        self.instrs[pc] = (op, arg)
        self.fast = None


@dataclass
class Executable:
    """A linked program: procs by index, the module body `main`, global slot names."""

    main: Code
    procs: list[Code]
    globals: list[str]
    program_name: str | None = None
    version: int = BYTECODE_VERSION


def _arg_text(op: Op, arg: Any, exe: Executable) -> str:
    if arg is None:
        return ""
    if op == Op.LOAD_CONST:
        return value_repr(arg)
    if op == Op.LOAD_GLOBAL:
        return f"{arg[0]} ({arg[1]})"
    if op == Op.STORE_GLOBAL:
        return f"{arg} ({exe.globals[arg]})"
    if op == Op.CALL:
        return f"{exe.procs[arg[0]].name} argc={arg[1]}"
    if op in (Op.CALL_BUILTIN, Op.CALL_ABILITY):
        return f"{arg[0].name} argc={arg[1]}"
    if op == Op.PARALLEL:
        starts, names, join = arg
        return " ".join(f"{n or '_'}@{s}" for s, n in zip(starts, names, strict=True)) + f" join@{join}"
    if op == Op.CHECK_TYPE:
        return f"{arg[0]} {arg[1]}"
    if op == Op.CHECK_VALUE:
        return f"{arg[0]} ({arg[1]})"
    return str(arg)


def disassemble(exe: Executable) -> str:
    """Text listing of every code object: pc, line:col, opcode, argument."""
    out = [f"; PL bytecode version {exe.version}"
           + (f", program {exe.program_name!r}" if exe.program_name else "")]
    for code in [*exe.procs, exe.main]:
        out.append(f"\n{code.kind} {code.name} (params={code.nparams}, locals={code.nlocals}) {code.file}")
        for pc, ((op, arg), sp) in enumerate(zip(code.instrs, code.spans, strict=True)):
            o = Op(op)
            out.append(f"  {pc:5d}  {sp.line:4d}:{sp.column:<3d}  {o.name:<14} {_arg_text(o, arg, exe)}".rstrip())
    return "\n".join(out)
