"""Superinstructions: the interpreter's private, fused copy of a code object.

`quicken(code)` returns a list as long as `code.instrs` in which some positions hold a
*fused* instruction that does the work of the instruction there and the next one (CPython's
`LOAD_FAST__LOAD_CONST` idea), or, for `local <compare> int constant` and its branch, the
next three. Every other position, and the second instruction of each
pair, keeps its original instruction, so a jump, a resume or a paused debugger may land
on any pc. The compiled bytecode (`Code.instrs`, the disassembly, `BYTECODE_VERSION`,
journals) does not change; only `Machine._exec` reads the fused copy.

A fused instruction still counts as the instructions it fuses: it takes each further
count from the slice's counter and, when the slice has no count left (the last instruction
of a slice, e.g. one instruction per slice under line hooks), has done only the work of
the instructions counted (`Machine._exec` completes what a StopIteration cut short).
So the instruction budget, slice boundaries (the interleaving of `parallel` branches),
error positions (pc is advanced to the second instruction before its work starts) and
error messages are those of the unfused instructions.
"""

from __future__ import annotations

from typing import Any

from vm.bytecode import Code, Op

# fused opcodes, beyond the bytecode's (never emitted by the compiler, never stored)
LL_LL = 60       # LOAD_LOCAL a; LOAD_LOCAL b           arg: (a, b)
LL_LC = 61       # LOAD_LOCAL a; LOAD_CONST c           arg: (a, c)
SL_LL = 62       # STORE_LOCAL a; LOAD_LOCAL b          arg: (a, b)
CMP_JUMP = 63    # LT|LE|GT|GE|EQ|NE; JUMP_IF_FALSE t   arg: (compare opcode, t)
LC_ADD = 64      # LOAD_CONST c; ADD   (c an int)       arg: c
LC_SUB = 65      # LOAD_CONST c; SUB   (c an int)       arg: c
LC_MUL = 66      # LOAD_CONST c; MUL   (c an int)       arg: c
LC_MOD = 67      # LOAD_CONST c; MOD   (c an int)       arg: c
SL_JUMP = 68     # STORE_LOCAL a; JUMP t                arg: (a, t)
SG_JUMP = 69     # STORE_GLOBAL a; JUMP t               arg: (a, t)
LLC_CMP_JUMP = 70  # LOAD_LOCAL a; LOAD_CONST c; compare; JUMP_IF_FALSE t  (c an int)  arg: (a, c, compare, t)
LGC_CMP_JUMP = 71  # the same with LOAD_GLOBAL (a, name)   arg: (a, c, compare, t, name)
LG_LG = 72       # LOAD_GLOBAL (a, name); LOAD_GLOBAL (b, name2)   arg: ((a, name), (b, name2))
CHECK_TYPE_ = 73   # CHECK_TYPE, renumbered into the fused group (reached in fewer tests), not fused
CHECK_VALUE_ = 74  # CHECK_VALUE, likewise
_RENUMBERED = {Op.CHECK_TYPE: CHECK_TYPE_, Op.CHECK_VALUE: CHECK_VALUE_}
FIRST_FUSED = LL_LL

_CONST_BINOP = {Op.ADD: LC_ADD, Op.SUB: LC_SUB, Op.MUL: LC_MUL, Op.MOD: LC_MOD}
_COMPARE = frozenset({Op.LT, Op.LE, Op.GT, Op.GE, Op.EQ, Op.NE})


def _fuse(instrs: list[tuple[int, Any]], pc: int) -> tuple[int, Any] | None:
    """The fused form of the instructions from `pc` on (pc + 1 exists), or None."""
    (op, arg), (op2, arg2) = instrs[pc], instrs[pc + 1]
    c = instrs[pc + 2] if pc + 2 < len(instrs) else None
    if op in (Op.LOAD_LOCAL, Op.LOAD_GLOBAL) and op2 == Op.LOAD_CONST and type(arg2) is int and c is not None \
            and c[0] in _COMPARE and pc + 3 < len(instrs) and instrs[pc + 3][0] == Op.JUMP_IF_FALSE:
        t = instrs[pc + 3][1]  # `while i < 10`, `if n == 0`
        return (LLC_CMP_JUMP, (arg, arg2, c[0], t)) if op == Op.LOAD_LOCAL else (LGC_CMP_JUMP, (arg[0], arg2, c[0], t, arg[1]))
    if op == Op.LOAD_GLOBAL and op2 == Op.LOAD_GLOBAL:
        return LG_LG, (arg, arg2)
    if op == Op.LOAD_CONST and op2 in _CONST_BINOP and type(arg) is int:
        return _CONST_BINOP[op2], arg
    if op2 == Op.JUMP and op in (Op.STORE_LOCAL, Op.STORE_GLOBAL):  # the end of a loop body
        return (SL_JUMP if op == Op.STORE_LOCAL else SG_JUMP), (arg, arg2)
    if op in _COMPARE and op2 == Op.JUMP_IF_FALSE:
        return CMP_JUMP, (op, arg2)
    if op2 == Op.LOAD_LOCAL and op in (Op.LOAD_LOCAL, Op.STORE_LOCAL):
        return (LL_LL if op == Op.LOAD_LOCAL else SL_LL), (arg, arg2)
    if op == Op.LOAD_LOCAL and op2 == Op.LOAD_CONST:
        # `x + 1`: leave the constant to pair with its operator (one type check fewer)
        if c is not None and c[0] in _CONST_BINOP and type(arg2) is int:
            return None
        return LL_LC, (arg, arg2)
    return None


def quicken(code: Code) -> list[tuple[int, Any]]:
    """The fused copy of `code.instrs` (see the module docstring); cached on the code."""
    instrs = code.instrs
    if code.fast is not None:  # `Code.emit` and `Code.patch` drop it
        return code.fast
    fast = list(instrs)
    for pc in range(len(instrs) - 1):
        fused = _fuse(instrs, pc)
        if fused is not None:
            fast[pc] = fused
    for pc, (op, arg) in enumerate(fast):
        if op in _RENUMBERED:
            fast[pc] = (_RENUMBERED[op], arg)
    code.fast = fast
    return fast
