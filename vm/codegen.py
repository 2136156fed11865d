"""Code generation: a checked `Unit` (AST) → an `Executable` of bytecode.

Names are resolved at compile time: locals to frame slots, module-level bindings to
global slots, calls to proc indices, builtins or abilities (in that order). Keyword
arguments and defaults are bound here, so calls are positional at run time; arguments
are evaluated in parameter order. The code assumes the checker accepted the unit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from abilities.registry import REGISTRY, AbilityParam, AbilityRegistry
from pl_lang import ast as A
from pl_lang.builtins import BUILTINS
from pl_lang.errors import PLCheckError
from pl_lang.loader import Unit
from vm.bytecode import Code, Executable, Op


def end_span(b: A.Block) -> A.Span:
    """The span of a block's closing brace."""
    s = b.span
    return A.Span(s.file, s.end_line, max(1, s.end_column - 1), s.end_line, s.end_column)


_BINOPS = {"+": Op.ADD, "-": Op.SUB, "*": Op.MUL, "/": Op.DIV, "%": Op.MOD, "==": Op.EQ,
           "!=": Op.NE, "<": Op.LT, "<=": Op.LE, ">": Op.GT, ">=": Op.GE}


@dataclass
class _Loop:
    continue_pc: int
    breaks: list[int] = field(default_factory=list)
    is_for: bool = False
    blocks: int = 0  # open try/step blocks when the loop started


@dataclass
class _Fn:
    code: Code
    scopes: list[dict[str, int]]
    in_proc: bool
    loops: list[_Loop] = field(default_factory=list)
    blocks: list[Op] = field(default_factory=list)  # closers of open try/step blocks

    def new_slot(self) -> int:
        slot = self.code.nlocals
        self.code.nlocals += 1
        return slot


class CodeGen:
    """Compiles a unit; use `compile_unit`."""

    def __init__(self, unit: Unit, registry: AbilityRegistry = REGISTRY) -> None:
        self.unit = unit
        self.registry = registry
        self.procs: dict[str, tuple[int, A.ProcDef]] = {}
        self.globals: dict[str, int] = {}
        self.codes: list[Code] = []
        self.fn: _Fn | None = None

    # -- driver -----------------------------------------------------------------------
    def run(self) -> Executable:
        program: A.Program | None = None
        for mod in self.unit.modules:
            for item in mod.items:
                if isinstance(item, A.ProcDef) and item.name not in self.procs:
                    self.procs[item.name] = (len(self.codes), item)
                    self.codes.append(Code(item.name, item.kind, mod.file, len(item.params)))
                elif isinstance(item, A.Let) and item.name not in self.globals:
                    self.globals[item.name] = len(self.globals)
                elif isinstance(item, A.Program) and program is None:
                    program = item
        for index, p in self.procs.values():
            self._proc(self.codes[index], p)
        main = Code(program.name if program else "<module>", "program" if program else "module",
                    self.unit.main.file)
        self.fn = _Fn(main, [], False)
        last = self.unit.main.span
        for mod in self.unit.modules:
            for item in mod.items:
                if not isinstance(item, A.ProcDef | A.Program | A.Import):
                    self._stmt(item)
        if program is not None:
            self.fn.scopes.append({})
            self._block(program.body)
            last = end_span(program.body)
        main.emit(Op.HALT, None, last)
        return Executable(main, self.codes, list(self.globals), program.name if program else None)

    def _proc(self, code: Code, p: A.ProcDef) -> None:
        scope = {prm.name: i for i, prm in enumerate(p.params)}
        code.nlocals = len(p.params)
        self.fn = _Fn(code, [scope], True)
        for i, prm in enumerate(p.params):
            if prm.type not in (None, "any"):
                code.emit(Op.CHECK_TYPE, (i, prm.type, prm.name), prm.span)
        self._block(p.body, new_scope=False)
        end = end_span(p.body)
        code.emit(Op.LOAD_CONST, None, end)
        code.emit(Op.RETURN, None, end)

    # -- helpers ----------------------------------------------------------------------
    @property
    def code(self) -> Code:
        assert self.fn is not None  # internal invariant, not a runtime check of PL input
        return self.fn.code

    def _emit(self, op: Op, arg: Any, span: A.Span) -> int:
        return self.code.emit(op, arg, span)

    def _here(self) -> int:
        return len(self.code.instrs)

    def _load(self, name: str, span: A.Span) -> None:
        fn = self.fn
        assert fn is not None
        for scope in reversed(fn.scopes):
            if name in scope:
                self._emit(Op.LOAD_LOCAL, scope[name], span)
                return
        if name in self.globals:
            self._emit(Op.LOAD_GLOBAL, (self.globals[name], name), span)
            return
        raise PLCheckError(f"undefined name '{name}'", span)

    def _store(self, name: str, span: A.Span) -> None:
        fn = self.fn
        assert fn is not None
        for scope in reversed(fn.scopes):
            if name in scope:
                self._emit(Op.STORE_LOCAL, scope[name], span)
                return
        self._emit(Op.STORE_GLOBAL, self.globals[name], span)

    def _block(self, b: A.Block, new_scope: bool = True) -> None:
        fn = self.fn
        assert fn is not None
        if new_scope:
            fn.scopes.append({})
        for s in b.stmts:
            self._stmt(s)
        if new_scope:
            fn.scopes.pop()

    def _close_blocks(self, down_to: int, span: A.Span) -> None:
        fn = self.fn
        assert fn is not None
        for closer in reversed(fn.blocks[down_to:]):
            self._emit(closer, None, span)

    # -- statements -------------------------------------------------------------------
    def _stmt(self, s: A.Stmt) -> None:
        fn = self.fn
        assert fn is not None
        if isinstance(s, A.ExprStmt):
            self._expr(s.expr)
            self._emit(Op.POP, None, s.span)
        elif isinstance(s, A.Let):
            self._expr(s.value)
            if s.type not in (None, "any"):
                self._emit(Op.CHECK_VALUE, (s.type, s.name), s.span)
            if fn.scopes:
                slot = fn.new_slot()
                fn.scopes[-1][s.name] = slot
                self._emit(Op.STORE_LOCAL, slot, s.span)
            else:
                self._emit(Op.STORE_GLOBAL, self.globals[s.name], s.span)
        elif isinstance(s, A.Assign):
            if s.op != "=":
                self._load(s.name, s.span)
                self._expr(s.value)
                self._emit(_BINOPS[s.op[0]], None, s.span)
            else:
                self._expr(s.value)
            self._store(s.name, s.span)
        elif isinstance(s, A.If):
            ends: list[int] = []
            for cond, body in s.branches:
                self._expr(cond)
                jf = self._emit(Op.JUMP_IF_FALSE, None, cond.span)
                self._block(body)
                ends.append(self._emit(Op.JUMP, None, body.span))
                self.code.patch(jf, self._here())
            if s.orelse is not None:
                self._block(s.orelse)
            for j in ends:
                self.code.patch(j, self._here())
        elif isinstance(s, A.While):
            top = self._here()
            self._expr(s.cond)
            jf = self._emit(Op.JUMP_IF_FALSE, None, s.span)
            loop = _Loop(top, blocks=len(fn.blocks))
            fn.loops.append(loop)
            self._block(s.body)
            fn.loops.pop()
            self._emit(Op.JUMP, top, s.span)
            self._finish_loop(loop, jf)
        elif isinstance(s, A.For):
            self._expr(s.iter)
            self._emit(Op.GET_ITER, None, s.iter.span)
            top = self._emit(Op.FOR_ITER, None, s.span)
            fn.scopes.append({})
            slot = fn.new_slot()
            fn.scopes[-1][s.var] = slot
            self._emit(Op.STORE_LOCAL, slot, s.span)
            loop = _Loop(top, is_for=True, blocks=len(fn.blocks))
            fn.loops.append(loop)
            self._block(s.body)
            fn.loops.pop()
            fn.scopes.pop()
            self._emit(Op.JUMP, top, s.span)
            self._finish_loop(loop, top)
        elif isinstance(s, A.Break | A.Continue):
            loop = fn.loops[-1]
            self._close_blocks(loop.blocks, s.span)
            if isinstance(s, A.Continue):
                self._emit(Op.JUMP, loop.continue_pc, s.span)
            else:
                if loop.is_for:
                    self._emit(Op.POP, None, s.span)
                loop.breaks.append(self._emit(Op.JUMP, None, s.span))
        elif isinstance(s, A.Return):
            if s.value is None:
                self._emit(Op.LOAD_CONST, None, s.span)
            else:
                self._expr(s.value)
            self._close_blocks(0, s.span)
            self._emit(Op.RETURN, None, s.span)
        elif isinstance(s, A.Fail):
            self._expr(s.message)
            self._emit(Op.FAIL, None, s.span)
        elif isinstance(s, A.Assert):
            self._expr(s.cond)
            if s.message is None:
                self._emit(Op.LOAD_CONST, "assertion failed", s.span)
            else:
                self._expr(s.message)
            self._emit(Op.ASSERT, None, s.span)
        elif isinstance(s, A.Try):
            tb = self._emit(Op.TRY_BEGIN, None, s.span)
            fn.blocks.append(Op.TRY_END)
            self._block(s.body)
            fn.blocks.pop()
            self._emit(Op.TRY_END, None, end_span(s.body))
            j = self._emit(Op.JUMP, None, s.span)
            self.code.patch(tb, self._here())
            fn.scopes.append({})
            slot = fn.new_slot()
            fn.scopes[-1][s.err] = slot
            self._emit(Op.STORE_LOCAL, slot, s.span)
            self._block(s.recover)
            fn.scopes.pop()
            self.code.patch(j, self._here())
        elif isinstance(s, A.Step):
            self._expr(s.name)
            self._emit(Op.STEP_BEGIN, None, s.span)
            fn.blocks.append(Op.STEP_END)
            self._block(s.body)
            fn.blocks.pop()
            self._emit(Op.STEP_END, None, end_span(s.body))
        elif isinstance(s, A.Parallel):
            par = self._emit(Op.PARALLEL, None, s.span)
            starts: list[int] = []
            saved_loops, saved_blocks = fn.loops, fn.blocks
            fn.loops, fn.blocks = [], []
            for br in s.branches:
                starts.append(self._here())
                self._block(br.body)
                self._emit(Op.BRANCH_END, None, end_span(br.body))
            fn.loops, fn.blocks = saved_loops, saved_blocks
            names = tuple(br.name for br in s.branches)
            self.code.patch(par, (tuple(starts), names, self._here()))
        else:  # pragma: no cover - the grammar has no other statements
            raise PLCheckError(f"cannot compile {type(s).__name__}", s.span)

    def _finish_loop(self, loop: _Loop, exit_jump: int) -> None:
        end = self._here()
        self.code.patch(exit_jump, end)
        for b in loop.breaks:
            self.code.patch(b, end)

    # -- expressions ------------------------------------------------------------------
    def _expr(self, e: A.Expr) -> None:
        if isinstance(e, A.Num):
            self._emit(Op.LOAD_CONST, e.value, e.span)
        elif isinstance(e, A.Str | A.Bool):
            self._emit(Op.LOAD_CONST, e.value, e.span)
        elif isinstance(e, A.NoneLit):
            self._emit(Op.LOAD_CONST, None, e.span)
        elif isinstance(e, A.Name):
            self._load(e.id, e.span)
        elif isinstance(e, A.Binary):
            op = e.op
            if op in ("and", "or"):
                self._logical(e)
                return
            self._expr(e.left)
            self._expr(e.right)
            self._emit(_BINOPS[op], None, e.span)
        elif isinstance(e, A.Unary):
            self._expr(e.operand)
            self._emit(Op.NEG if e.op == "-" else Op.NOT, None, e.span)
        elif isinstance(e, A.ListExpr):
            for x in e.items:
                self._expr(x)
            self._emit(Op.BUILD_LIST, len(e.items), e.span)
        elif isinstance(e, A.RecordExpr):
            for _, v in e.fields:
                self._expr(v)
            self._emit(Op.BUILD_RECORD, tuple(k for k, _ in e.fields), e.span)
        elif isinstance(e, A.Index):
            self._expr(e.obj)
            self._expr(e.index)
            self._emit(Op.INDEX, None, e.span)
        elif isinstance(e, A.Field):
            self._expr(e.obj)
            self._emit(Op.FIELD, e.name, e.span)
        elif isinstance(e, A.Call):
            self._call(e)
        else:  # pragma: no cover
            raise PLCheckError(f"cannot compile {type(e).__name__}", e.span)

    def _logical(self, e: A.Binary) -> None:
        """Strict, short-circuit `and`/`or`: both operands must be bool."""
        self._expr(e.left)
        if e.op == "and":
            j1 = self._emit(Op.JUMP_IF_FALSE, None, e.left.span)
            self._expr(e.right)
            j2 = self._emit(Op.JUMP_IF_FALSE, None, e.right.span)
            self._emit(Op.LOAD_CONST, True, e.span)
            j3 = self._emit(Op.JUMP, None, e.span)
            self.code.patch(j1, self._here())
            self.code.patch(j2, self._here())
            self._emit(Op.LOAD_CONST, False, e.span)
        else:
            j1 = self._emit(Op.JUMP_IF_FALSE, None, e.left.span)
            self._emit(Op.LOAD_CONST, True, e.span)
            j3 = self._emit(Op.JUMP, None, e.span)
            self.code.patch(j1, self._here())
            self._expr(e.right)
            j2 = self._emit(Op.JUMP_IF_FALSE, None, e.right.span)
            self._emit(Op.LOAD_CONST, True, e.span)
            j4 = self._emit(Op.JUMP, None, e.span)
            self.code.patch(j2, self._here())
            self._emit(Op.LOAD_CONST, False, e.span)
            self.code.patch(j4, self._here())
        self.code.patch(j3, self._here())

    def _bind(self, params: Sequence[AbilityParam | A.Param], c: A.Call) -> None:
        kw = {k.name: k.value for k in c.kwargs}
        for i, p in enumerate(params):
            if i < len(c.args):
                self._expr(c.args[i])
            elif p.name in kw:
                self._expr(kw[p.name])
            elif isinstance(p, A.Param):
                if p.default is None:
                    raise PLCheckError(f"missing argument '{p.name}'", c.span)
                self._expr(p.default)
            else:
                if p.required:
                    raise PLCheckError(f"missing argument '{p.name}'", c.span)
                self._emit(Op.LOAD_CONST, p.default, c.span)

    def _call(self, c: A.Call) -> None:
        if c.func in self.procs:
            index, p = self.procs[c.func]
            self._bind(p.params, c)
            self._emit(Op.CALL, (index, len(p.params)), c.span)
        elif c.func in BUILTINS:
            b = BUILTINS[c.func]
            if b.variadic:
                for x in c.args:
                    self._expr(x)
                self._emit(Op.CALL_BUILTIN, (b, len(c.args)), c.span)
            else:
                self._bind(b.params, c)
                self._emit(Op.CALL_BUILTIN, (b, len(b.params)), c.span)
        elif c.func in self.registry:
            ability = self.registry[c.func]
            self._bind(ability.params, c)
            self._emit(Op.CALL_ABILITY, (ability, len(ability.params)), c.span)
        else:
            raise PLCheckError(f"unknown proc or ability '{c.func}'", c.span)


def compile_unit(unit: Unit, registry: AbilityRegistry = REGISTRY) -> Executable:
    """Compile a checked unit to bytecode."""
    return CodeGen(unit, registry).run()
