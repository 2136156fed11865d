"""The PL virtual machine: `Machine(exe, backend).run()` executes a compiled program.

The interpreter loop (`Machine._exec`) runs one task for a slice of instructions; the
scheduler (`vm.scheduler`) picks ready tasks round-robin and, when none is ready, waits
for the backend's next completion. Runaway programs are stopped by an instruction budget
and a recursion limit.
"""

from __future__ import annotations

import sys
from operator import length_hint
from typing import Any, TextIO

from pl_lang.builtins import ARG_CHECKS, check_args
from pl_lang.errors import PLRuntimeError
from pl_lang.types import is_instance, to_str, type_name
from vm.backend import Backend
from vm.bytecode import Executable, Op
from vm.hooks import Hooks
from vm.limits import Limits
from vm.quicken import FIRST_FUSED, LC_ADD, LC_MOD, LGC_CMP_JUMP, LLC_CMP_JUMP
from vm.recovery import Recovery
from vm.scheduler import _FINISH, _PAUSE, _SLICE_END, _SUSPEND, SLICE, RunResult, Scheduler
from vm.tasks import TRY, Block, Frame, Task, TaskState
from vm.values import binop, compare, equal, failure, get_field, index_failure

__all__ = ["DEFAULT_MAX_DEPTH", "DEFAULT_MAX_INSTRUCTIONS", "SLICE", "Machine", "RunResult"]

DEFAULT_MAX_INSTRUCTIONS = 50_000_000
DEFAULT_MAX_DEPTH = 200
_BIG = 1 << 4096
"""Ints beyond this magnitude are charged their size in digits."""
PRESIZE: dict[str, Any] = {
    "range": lambda a, b=None, step=1: len(range(0, a) if b is None else range(a, b, step)) if step else 0,
    "append": lambda xs, v: len(xs) + 1,
}
"""Builtins whose result size [elements] is known before they build it."""

_UNSET: Any = type("Unset", (), {"__repr__": lambda self: "<unset>"})()
_DONE: Any = object()


class Machine(Recovery, Scheduler):
    """Executes an `Executable` against a `Backend`; `print` writes to `out`."""

    def __init__(self, exe: Executable, backend: Backend, *, out: TextIO | None = None,
                 max_instructions: int = DEFAULT_MAX_INSTRUCTIONS, max_depth: int = DEFAULT_MAX_DEPTH,
                 hooks: Hooks | None = None, limits: Limits | None = None) -> None:
        super().__init__(exe, backend, max_instructions, max_depth, hooks, limits)
        self.out = out if out is not None else sys.stdout
        self.globals: list[Any] = [_UNSET] * len(exe.globals)

    def _print(self, args: list[Any]) -> None:
        text = " ".join(to_str(a) for a in args) + "\n"
        self._charge(len(text), "str")
        self.out.write(text)

    def _charge(self, size: int, what: str) -> None:
        """Charge the budget for a value of `size` units about to be built (or just built),
        after checking the value size and, for large ones, the memory limit."""
        self.meter.value(size, what)
        self.charged += size
        if self.executed + self.charged > self.max_instructions:
            raise self.budget_error()

    def _charge_int(self, v: int) -> None:
        self._charge(int(abs(v).bit_length() * 0.30103) + 1, "int")

    def _charge_result(self, v: Any) -> None:
        t = type(v)
        if t is str or t is list:
            self._charge(len(v), type_name(v))
        elif t is int and not -_BIG < v < _BIG:
            self._charge_int(v)

    # -- the interpreter loop ---------------------------------------------------------
    def _exec(self, task: Task, limit: int) -> tuple[int, int]:
        frames = task.frames
        frame = frames[-1]
        code = frame.fast  # the instructions, some pairs fused (vm.quicken)
        pc = frame.pc
        locs = frame.locals
        stack = task.stack
        push = stack.append
        pop = stack.pop
        glob = self.globals
        procs = self.exe.procs
        right: Any = None
        obj: Any = None
        cond: Any = None
        big, nbig = _BIG, -_BIG
        _type, _int = type, int  # locals: cheaper than builtins lookups on the hot path
        max_depth, depth_offset = self.max_depth, task.depth_offset
        op = arg = 0
        n = -1
        it = iter(range(limit))  # the slice's counts; a fused pair takes its second with nxt
        nxt = next
        try:
            for n in it:
                op, arg = code[pc]
                pc += 1
                if op >= 60:  # pair superinstructions (vm.quicken): the first's work, then the
                    # second's count (StopIteration at the slice's end), pc to the second, its work
                    if op < 64:  # the pairs of loads, stores and compare-and-branch
                        if op == 61:  # LL_LC: LOAD_LOCAL a; LOAD_CONST c
                            push(locs[arg[0]])
                            n = nxt(it)
                            pc += 1
                            push(arg[1])
                        elif op == 63:  # CMP_JUMP: LT|LE|GT|GE|EQ|NE; JUMP_IF_FALSE t
                            right = pop()
                            obj = stack[-1]
                            cmp = arg[0]
                            if _type(obj) is _int and _type(right) is _int:
                                if cmp == 15:
                                    cond = obj < right
                                elif cmp == 16:
                                    cond = obj <= right
                                elif cmp == 17:
                                    cond = obj > right
                                elif cmp == 18:
                                    cond = obj >= right
                                else:
                                    cond = obj == right if cmp == 13 else obj != right
                            elif cmp == 13:
                                cond = equal(obj, right)
                            elif cmp == 14:
                                cond = not equal(obj, right)
                            else:
                                cond = compare(cmp, obj, right)
                            stack[-1] = cond
                            n = nxt(it)
                            pc += 1
                            del stack[-1]
                            if cond is not True:
                                if cond is False:
                                    pc = arg[1]
                                else:
                                    raise PLRuntimeError(f"condition must be bool, not {type_name(cond)}")
                        elif op == 60:  # LL_LL: LOAD_LOCAL a; LOAD_LOCAL b
                            push(locs[arg[0]])
                            n = nxt(it)
                            pc += 1
                            push(locs[arg[1]])
                        else:  # 62 SL_LL: STORE_LOCAL a; LOAD_LOCAL b
                            locs[arg[0]] = pop()
                            n = nxt(it)
                            pc += 1
                            push(locs[arg[1]])
                    elif op < 70:  # constant operands, the stores ending a loop body
                        if op == 64:  # LC_ADD: LOAD_CONST c; ADD  (the push of c is skipped)
                            n = nxt(it)
                            pc += 1
                            obj = stack[-1]
                            right = arg
                            if _type(obj) is _int:
                                right = obj + right
                                if (right > 1073741823 or right < -1073741823) and not nbig < right < big:
                                    self._charge_int(right)
                            else:
                                right = binop(6, obj, right, self._charge)
                            stack[-1] = right
                        elif op == 68:  # SL_JUMP: STORE_LOCAL a; JUMP t
                            locs[arg[0]] = pop()
                            n = nxt(it)
                            pc = arg[1]
                        elif op == 67 or op == 65:  # LC_MOD, LC_SUB: LOAD_CONST c; MOD|SUB
                            n = nxt(it)
                            pc += 1
                            obj = stack[-1]
                            right = arg
                            if _type(obj) is _int:
                                stack[-1] = obj % right if op == 67 else obj - right
                            else:
                                stack[-1] = binop(10 if op == 67 else 7, obj, right, self._charge)
                        elif op == 66:  # LC_MUL: LOAD_CONST c; MUL
                            n = nxt(it)
                            pc += 1
                            obj = stack[-1]
                            right = arg
                            if _type(obj) is _int:
                                right = obj * right
                                if not nbig < right < big:
                                    self._charge_int(right)
                            else:
                                right = binop(8, obj, right, self._charge)
                            stack[-1] = right
                        else:  # SG_JUMP: STORE_GLOBAL a; JUMP t
                            glob[arg[0]] = pop()
                            n = nxt(it)
                            pc = arg[1]
                    elif op == 70 or op == 71:  # L[LG]C_CMP_JUMP: LOAD_LOCAL|GLOBAL a; LOAD_CONST c; compare; JUMP_IF_FALSE t
                        if op == 70:
                            obj = locs[arg[0]]
                        else:
                            obj = glob[arg[0]]
                            if obj is _UNSET:
                                raise PLRuntimeError(f"'{arg[4]}' is used before its definition")
                        n = nxt(it)
                        pc += 1
                        n = nxt(it)
                        pc += 1
                        right = arg[1]
                        cmp = arg[2]
                        if _type(obj) is _int:
                            if cmp == 15:
                                cond = obj < right
                            elif cmp == 16:
                                cond = obj <= right
                            elif cmp == 17:
                                cond = obj > right
                            elif cmp == 18:
                                cond = obj >= right
                            else:
                                cond = obj == right if cmp == 13 else obj != right
                        else:
                            push(obj)  # the left operand on the stack while it compares, as unfused
                            if cmp == 13:
                                cond = equal(obj, right)
                            elif cmp == 14:
                                cond = not equal(obj, right)
                            else:
                                cond = compare(cmp, obj, right)
                            del stack[-1]
                        n = nxt(it)
                        pc += 1
                        if cond is not True:
                            if cond is False:
                                pc = arg[3]
                            else:
                                raise PLRuntimeError(f"condition must be bool, not {type_name(cond)}")
                    elif op == 73:  # CHECK_TYPE (renumbered)
                        if _type(locs[arg[0]]) not in arg[3] and not is_instance(locs[arg[0]], arg[1]):
                            raise _argument_error(frames, arg)
                    elif op == 74:  # CHECK_VALUE (renumbered)
                        if _type(stack[-1]) not in arg[2] and not is_instance(stack[-1], arg[0]):
                            raise PLRuntimeError(f"{arg[1]} must be {arg[0]}, not {type_name(stack[-1])}")
                    elif op == 72:  # LG_LG: LOAD_GLOBAL a; LOAD_GLOBAL b
                        right = glob[arg[0][0]]
                        if right is _UNSET:
                            raise PLRuntimeError(f"'{arg[0][1]}' is used before its definition")
                        push(right)
                        n = nxt(it)
                        pc += 1
                        right = glob[arg[1][0]]
                        if right is _UNSET:
                            raise PLRuntimeError(f"'{arg[1][1]}' is used before its definition")
                        push(right)
                    else:
                        raise PLRuntimeError(f"bad opcode {op}")
                elif op == 1:  # LOAD_LOCAL
                    push(locs[arg])
                elif op == 0:  # LOAD_CONST
                    push(arg)
                elif op == 2:  # STORE_LOCAL
                    locs[arg] = pop()
                elif op == 20:  # JUMP_IF_FALSE
                    right = pop()
                    if right is not True:
                        if right is False:
                            pc = arg
                        else:
                            raise PLRuntimeError(f"condition must be bool, not {type_name(right)}")
                elif op == 6:  # ADD
                    right = pop()
                    obj = stack[-1]
                    if _type(obj) is _int and _type(right) is _int:
                        right = obj + right
                        if (right > 1073741823 or right < -1073741823) and not nbig < right < big:
                            self._charge_int(right)
                    else:  # floats, strs, lists; bools are not numbers
                        right = binop(op, obj, right, self._charge)
                    stack[-1] = right
                elif op == 15:  # LT
                    right = pop()
                    obj = stack[-1]
                    if _type(obj) is _int and _type(right) is _int:
                        stack[-1] = obj < right
                    else:
                        stack[-1] = compare(op, obj, right)
                elif op == 19:  # JUMP
                    pc = arg
                elif op < 11:
                    if op == 3:  # LOAD_GLOBAL
                        right = glob[arg[0]]
                        if right is _UNSET:
                            raise PLRuntimeError(f"'{arg[1]}' is used before its definition")
                        push(right)
                    elif op == 4:  # STORE_GLOBAL
                        glob[arg] = pop()
                    elif op == 10:  # MOD
                        right = pop()
                        obj = stack[-1]
                        if _type(obj) is _int and _type(right) is _int:
                            stack[-1] = obj % right
                        else:
                            stack[-1] = binop(op, obj, right, self._charge)
                    elif op == 7:  # SUB
                        right = pop()
                        obj = stack[-1]
                        if _type(obj) is _int and _type(right) is _int:
                            stack[-1] = obj - right
                        else:
                            stack[-1] = binop(op, obj, right, self._charge)
                    elif op == 8:  # MUL
                        right = pop()
                        obj = stack[-1]
                        if _type(obj) is _int and _type(right) is _int:
                            right = obj * right
                            if not nbig < right < big:
                                self._charge_int(right)
                        else:  # floats, poses, repeated strs and lists (charged first)
                            right = binop(op, obj, right, self._charge)
                        stack[-1] = right
                    elif op == 5:  # POP
                        pop()
                    elif op == 9:  # DIV
                        right = pop()
                        obj = stack[-1]
                        if _type(obj) is _int and _type(right) is _int:
                            stack[-1] = obj / right
                        else:
                            stack[-1] = binop(op, obj, right, self._charge)
                elif op < 34:
                    if op == 33:  # CHECK_TYPE
                        if type(locs[arg[0]]) not in arg[3] and not is_instance(locs[arg[0]], arg[1]):
                            raise _argument_error(frames, arg)
                    elif op == 29:  # CALL
                        callee = procs[arg[0]]
                        if len(frames) + depth_offset >= max_depth:
                            raise PLRuntimeError(f"recursion limit of {self.max_depth} calls exceeded in '{callee.name}'")
                        frame.pc = pc
                        nargs = arg[1]
                        if nargs:
                            locs = stack[-nargs:]
                            del stack[-nargs:]
                        else:
                            locs = []
                        if callee.nlocals > nargs:
                            locs.extend([None] * (callee.nlocals - nargs))
                        frame = Frame(callee, locs, len(stack))
                        frames.append(frame)
                        code = frame.fast
                        pc = 0
                    elif op == 32:  # RETURN
                        right = pop()
                        del stack[frame.base:]
                        frames.pop()
                        frame = frames[-1]
                        code = frame.fast
                        pc = frame.pc
                        locs = frame.locals
                        push(right)
                    elif op == 28:  # FOR_ITER
                        right = next(stack[-1], _DONE)
                        if right is _DONE:
                            pop()
                            pc = arg
                        else:
                            push(right)
                    elif op == 13:  # EQ
                        right = pop()
                        obj = stack[-1]
                        stack[-1] = obj == right if _type(obj) is _int and _type(right) is _int else equal(obj, right)
                    elif op == 14:  # NE
                        right = pop()
                        obj = stack[-1]
                        stack[-1] = obj != right if _type(obj) is _int and _type(right) is _int else not equal(obj, right)
                    elif op == 16 or op == 17 or op == 18:  # LE GT GE
                        right = pop()
                        stack[-1] = compare(op, stack[-1], right)
                    elif op == 25:  # INDEX
                        right = pop()
                        obj = stack[-1]
                        if type(right) is bool or (type(obj) is list and type(right) is not int) \
                                or (type(obj) is not list and type(obj) is not dict and type(obj) is not str):
                            raise PLRuntimeError(index_failure(obj, right).message)
                        stack[-1] = obj[right]
                    elif op == 26:  # FIELD
                        right = stack[-1]
                        if type(right) is dict and arg in right:
                            stack[-1] = right[arg]
                        else:
                            stack[-1] = get_field(right, arg)
                    elif op == 23:  # BUILD_LIST
                        if arg:
                            right = stack[-arg:]
                            del stack[-arg:]
                        else:
                            right = []
                        push(right)
                    elif op == 27:  # GET_ITER
                        right = stack[-1]
                        if type(right) is not list:
                            raise PLRuntimeError(f"for loops iterate over a list, not {type_name(right)}")
                        stack[-1] = iter(right)
                    elif op == 30:  # CALL_BUILTIN
                        b, k = arg
                        if k:
                            right = stack[-k:]
                            del stack[-k:]
                        else:
                            right = []
                        if b.fn is None:
                            self._print(right)
                            push(None)
                        else:
                            if b.name in ARG_CHECKS:
                                check_args(b, right)
                            if b.name in PRESIZE:  # charged before it is built
                                self._charge(PRESIZE[b.name](*right), "list")
                                push(b.fn(*right))
                            else:
                                obj = b.fn(*right)
                                self._charge_result(obj)
                                push(obj)
                    elif op == 31:  # CALL_ABILITY
                        ability, k = arg
                        values = stack[-k:] if k else []
                        if k:
                            del stack[-k:]
                        frame.pc = pc
                        task.call = self._ability_call(task, ability, values)
                        task.state = TaskState.WAITING
                        return n + 1, _SUSPEND
                    elif op == 24:  # BUILD_RECORD
                        k = len(arg)
                        right = dict(zip(arg, stack[-k:], strict=True)) if k else {}
                        if k:
                            del stack[-k:]
                        push(right)
                    elif op == 11:  # NEG
                        right = stack[-1]
                        if type(right) is bool:
                            raise TypeError("bool")
                        stack[-1] = -right
                    elif op == 12:  # NOT
                        right = stack[-1]
                        if right is True:
                            stack[-1] = False
                        elif right is False:
                            stack[-1] = True
                        else:
                            raise PLRuntimeError(f"'not' needs a bool, not {type_name(right)}")
                else:
                    if op == 43:  # CHECK_VALUE
                        if type(stack[-1]) not in arg[2] and not is_instance(stack[-1], arg[0]):
                            raise PLRuntimeError(f"{arg[1]} must be {arg[0]}, not {type_name(stack[-1])}")
                    elif op == 34:  # STEP_BEGIN
                        frame.pc = pc
                        if self._open_step(task, frame, pop()) == _PAUSE:
                            return n + 1, _PAUSE
                        pc = frame.pc  # past the step's end if a hook skipped it
                    elif op == 35:  # STEP_END
                        blk = frame.blocks.pop()
                        if blk.step is not None and self._close_step(task, blk.step, "completed", None):
                            frame.pc = pc
                            return n + 1, _PAUSE
                    elif op == 36:  # TRY_BEGIN
                        frame.blocks.append(Block(TRY, arg, len(stack)))
                    elif op == 37:  # TRY_END
                        frame.blocks.pop()
                    elif op == 38:  # FAIL
                        raise PLRuntimeError(to_str(pop()), error_kind="fail")
                    elif op == 39:  # ASSERT
                        right = pop()
                        cond = pop()
                        if cond is not True:
                            if cond is False:
                                raise PLRuntimeError(to_str(right), error_kind="assert")
                            raise PLRuntimeError(f"assert condition must be bool, not {type_name(cond)}")
                    elif op == 40:  # PARALLEL
                        frame.pc = pc
                        self._spawn(task, frame, arg)
                        return n + 1, _SUSPEND
                    elif op >= 44:  # the recovery constructs (vm.recovery)
                        frame.pc = pc
                        if self._recovery(task, frame, op, arg):
                            return n + 1, _SUSPEND
                        pc = frame.pc
                    elif op == 41 or op == 42:  # BRANCH_END, HALT
                        frame.pc = pc
                        return n + 1, _FINISH
                    else:
                        raise PLRuntimeError(f"bad opcode {op}")
        except PLRuntimeError as e:
            frame.pc = pc
            if e.span is None:
                e.span = frame.code.spans[pc - 1]
            raise
        except Exception as e:
            frame.pc = pc
            if op >= FIRST_FUSED and type(e) is StopIteration and not length_hint(it):
                # the counter: the slice ended after the first instruction of a fused pair
                if LC_ADD <= op <= LC_MOD:
                    push(arg)
                elif op == LLC_CMP_JUMP or op == LGC_CMP_JUMP:  # what the instructions counted left
                    last = frame.instrs[pc - 1][0]
                    if last == 1 or last == 3 or last == 0:  # LOAD_LOCAL|GLOBAL, LOAD_CONST
                        push(obj)
                        if last == 0:
                            push(arg[1])
                    else:  # the comparison
                        push(cond)
                return limit, _SLICE_END
            if op >= FIRST_FUSED:  # the half of the pair that raised
                op, arg = frame.instrs[pc - 1]
            err = failure(op, arg, e, stack, right)
            err.span = frame.code.spans[pc - 1]
            raise err from e
        frame.pc = pc
        return n + 1, _SLICE_END


def _argument_error(frames: list[Frame], arg: Any) -> PLRuntimeError:
    """CHECK_TYPE's error: argument `arg[2]` of the innermost frame's proc is not a `arg[1]`;
    reported at the call."""
    frame = frames[-1]
    err = PLRuntimeError(f"argument '{arg[2]}' of {frame.code.name} must be {arg[1]}, "
                         f"not {type_name(frame.locals[arg[0]])}")
    if len(frames) > 1:
        caller = frames[-2]
        err.span = caller.code.spans[caller.pc - 1]
    return err


def op_name(op: int) -> str:
    return Op(op).name
