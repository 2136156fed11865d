"""The PL checker: static errors found before anything runs.

It reports undefined names (with "did you mean"), duplicate definitions, calls of unknown
procs or abilities, arity and keyword arguments of procs, builtins and abilities,
assignment to `let` bindings and parameters, `break`/`continue` outside a loop, `return`
outside a proc or inside a parallel branch, unknown type names and obvious type errors
on literals (`1 + "a"`, `if 3 { }`, `move_to(robot: 5)` where robot is a str).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from abilities.registry import PL_TYPES, REGISTRY, AbilityParam, AbilityRegistry
from pl_lang import ast as A
from pl_lang.builtins import BUILTINS
from pl_lang.errors import PLCheckError, PLCheckErrors, did_you_mean
from pl_lang.loader import Unit
from pl_lang.types import accepts


@dataclass(frozen=True)
class Signature:
    """What the checker and code generator know of a callable."""

    name: str
    kind: str  # "proc", "operation", "builtin" or "ability"
    params: tuple[AbilityParam, ...]
    variadic: bool = False
    result: str = "any"


@dataclass(frozen=True)
class Binding:
    name: str
    kind: str  # "let", "var", "param", "for", "err"
    span: A.Span
    type: str | None = None


_NUM = ("int", "float")
_ARITH_OK: dict[str, set[tuple[str, str]]] = {
    "+": {(a, b) for a in _NUM for b in _NUM} | {("str", "str"), ("list", "list")},
    "-": {(a, b) for a in _NUM for b in _NUM},
    "/": {(a, b) for a in _NUM for b in _NUM},
    "%": {(a, b) for a in _NUM for b in _NUM},
    "*": {(a, b) for a in _NUM for b in _NUM} | {("pose", "pose"), ("str", "int"), ("list", "int")},
    "<": {(a, b) for a in _NUM for b in _NUM} | {("str", "str")},
}
for _op in ("<=", ">", ">="):
    _ARITH_OK[_op] = _ARITH_OK["<"]
_POSE_BUILTINS = ("pose", "translate", "rotate", "inverse")
KEYWORDS = frozenset(
    "import proc operation program let var if elif else while for in break continue return fail "
    "assert try recover step parallel branch not and or true false none".split())
"""Words that cannot name a binding, parameter or proc (some are only keywords in context)."""


def literal_type(e: A.Expr) -> str | None:
    """The type of an expression when it is obvious from literals alone."""
    t = type(e)
    if t is A.Num:
        return "float" if e.unit is not None or isinstance(e.magnitude, float) else "int"  # type: ignore[union-attr]
    if t is A.Str:
        return "str"
    if t is A.Bool:
        return "bool"
    if t is A.NoneLit:
        return "none"
    if t is A.ListExpr:
        return "list"
    if t is A.RecordExpr:
        return "record"
    if t is A.Call and e.func in _POSE_BUILTINS:  # type: ignore[union-attr]
        return "pose"
    if t is A.Unary and e.op == "-":  # type: ignore[union-attr]
        inner = literal_type(e.operand)  # type: ignore[union-attr]
        return inner if inner in _NUM else None
    return None


def is_constant(e: A.Expr) -> bool:
    """Whether `e` uses no names (a valid parameter default)."""
    if isinstance(e, A.Name):
        return False
    if isinstance(e, A.Call):
        return e.func in BUILTINS and all(is_constant(a) for a in e.args) and all(is_constant(k.value) for k in e.kwargs)
    if isinstance(e, A.Unary):
        return is_constant(e.operand)
    if isinstance(e, A.Binary):
        return is_constant(e.left) and is_constant(e.right)
    if isinstance(e, A.ListExpr):
        return all(is_constant(x) for x in e.items)
    if isinstance(e, A.RecordExpr):
        return all(is_constant(v) for _, v in e.fields)
    if isinstance(e, A.Index):
        return is_constant(e.obj) and is_constant(e.index)
    if isinstance(e, A.Field):
        return is_constant(e.obj)
    return True


def signatures(unit: Unit, registry: AbilityRegistry = REGISTRY) -> dict[str, Signature]:
    """Callable name → signature: procs and operations of `unit`, builtins, abilities."""
    sigs: dict[str, Signature] = {}
    for name, a in registry.items():
        sigs[name] = Signature(name, "ability", a.params, False, a.result)
    for name, b in BUILTINS.items():
        sigs[name] = Signature(name, "builtin", b.params, b.variadic, b.result)
    for mod in unit.modules:
        for item in mod.items:
            if isinstance(item, A.ProcDef) and item.name not in BUILTINS:
                params = tuple(AbilityParam(p.name, p.type or "any", None if p.default is None else p.default)
                               if p.default is not None else AbilityParam(p.name, p.type or "any")
                               for p in item.params)
                sigs[item.name] = Signature(item.name, item.kind, params, False, item.result or "any")
    return sigs


class Checker:
    """Walks a `Unit` and collects `PLCheckError`s."""

    def __init__(self, unit: Unit, registry: AbilityRegistry = REGISTRY) -> None:
        self.unit = unit
        self.registry = registry
        self.errors: list[PLCheckError] = []
        self.sigs = signatures(unit, registry)
        self.globals: dict[str, Binding] = {}
        self.defined_globals: set[str] = set()
        self.scopes: list[dict[str, Binding]] = []
        self.loops = 0
        self.in_proc = False
        self.in_branch = False
        self.top_level = False
        self._stmt: dict[type, Callable[[Any], None]] = {
            A.Let: self._let, A.Assign: self._assign, A.ExprStmt: self._expr_stmt, A.If: self._if,
            A.While: self._while, A.For: self._for, A.Break: self._break, A.Continue: self._break,
            A.Return: self._return, A.Fail: self._fail, A.Assert: self._assert, A.Try: self._try,
            A.Step: self._step, A.Parallel: self._parallel,
        }

    def error(self, message: str, span: A.Span, hint: str | None = None) -> None:
        self.errors.append(PLCheckError(message, span, hint))

    def _name_ok(self, name: str, span: A.Span) -> None:
        if name in KEYWORDS:
            self.error(f"'{name}' is a keyword and cannot be used as a name", span)

    # -- driver -----------------------------------------------------------------------
    def run(self) -> list[PLCheckError]:
        procs: dict[str, A.ProcDef] = {}
        programs: list[A.Program] = []
        for mod in self.unit.modules:
            for item in mod.items:
                if isinstance(item, A.ProcDef):
                    if item.name in BUILTINS:
                        self.error(f"cannot define '{item.name}': it is a builtin", item.span)
                    elif item.name in procs:
                        first = procs[item.name].span
                        self.error(f"duplicate definition of '{item.name}'", item.span,
                                   f"first defined at {first}")
                    else:
                        procs[item.name] = item
                elif isinstance(item, A.Program):
                    programs.append(item)
                elif isinstance(item, A.Let):
                    if item.name in self.globals:
                        self.error(f"duplicate definition of '{item.name}'", item.span,
                                   f"first defined at {self.globals[item.name].span}")
                    else:
                        self.globals[item.name] = Binding(item.name, "var" if item.mutable else "let", item.span, item.type)
        for extra in programs[1:]:
            self.error("more than one program", extra.span, f"first program at {programs[0].span}")
        for p in procs.values():
            self._proc(p)
        for mod in self.unit.modules:
            self.top_level = True
            self.scopes = []
            for item in mod.items:
                if not isinstance(item, A.ProcDef | A.Program | A.Import):
                    self._s(item)
            self.top_level = False
        self.defined_globals = set(self.globals)
        for prog in programs[:1]:
            self.scopes = []
            self._block(prog.body)
        return self.errors

    def _proc(self, p: A.ProcDef) -> None:
        if p.result is not None:
            self._type(p.result, p.span)
        scope: dict[str, Binding] = {}
        self._name_ok(p.name, p.span)
        for prm in p.params:
            self._name_ok(prm.name, prm.span)
            if prm.name in scope:
                self.error(f"duplicate parameter '{prm.name}'", prm.span)
            scope[prm.name] = Binding(prm.name, "param", prm.span, prm.type)
            if prm.type is not None:
                self._type(prm.type, prm.span)
            if prm.default is not None:
                if not is_constant(prm.default):
                    self.error(f"default of parameter '{prm.name}' must be a constant", prm.default.span)
                else:
                    self._e(prm.default)
                    self._literal_fits(prm.type, prm.default, f"default of parameter '{prm.name}'")
        seen_default = False
        for prm in p.params:
            if prm.default is not None:
                seen_default = True
            elif seen_default:
                self.error(f"parameter '{prm.name}' without default follows one with a default", prm.span)
        saved = (self.scopes, self.in_proc, self.loops)
        self.scopes, self.in_proc, self.loops = [scope], True, 0
        self._block(p.body, new_scope=False)
        self.scopes, self.in_proc, self.loops = saved

    def _type(self, name: str, span: A.Span) -> None:
        if name not in PL_TYPES:
            dym = did_you_mean(name, PL_TYPES)
            self.error(f"unknown type '{name}'" + (f"; did you mean '{dym}'?" if dym else ""), span,
                       "available types: " + ", ".join(PL_TYPES))

    def _literal_fits(self, declared: str | None, e: A.Expr, what: str) -> None:
        if declared is None or declared not in PL_TYPES:
            return
        lt = literal_type(e)
        if lt is not None and not accepts(declared, lt):
            self.error(f"{what} must be {declared}, not {lt}", e.span)

    # -- scopes -----------------------------------------------------------------------
    def _lookup(self, name: str) -> Binding | None:
        for scope in reversed(self.scopes):
            b = scope.get(name)
            if b is not None:
                return b
        g = self.globals.get(name)
        if g is None or (self.top_level and name not in self.defined_globals):
            return None
        return g

    def _visible(self) -> Iterable[str]:
        names: set[str] = set(self.globals)
        for s in self.scopes:
            names.update(s)
        return names

    def _declare(self, b: Binding) -> None:
        self._name_ok(b.name, b.span)
        if not self.scopes:  # module level: a global
            self.defined_globals.add(b.name)
            return
        scope = self.scopes[-1]
        if b.name in scope:
            self.error(f"'{b.name}' is already defined in this scope", b.span,
                       f"first defined at {scope[b.name].span}")
        scope[b.name] = b

    def _block(self, b: A.Block, new_scope: bool = True) -> None:
        if new_scope:
            self.scopes.append({})
        for s in b.stmts:
            self._stmt[type(s)](s)
        if new_scope:
            self.scopes.pop()

    def _s(self, s: A.Stmt) -> None:
        self._stmt[type(s)](s)

    # -- statements -------------------------------------------------------------------
    def _let(self, s: A.Let) -> None:
        self._e(s.value)
        if s.type is not None:
            self._type(s.type, s.span)
            self._literal_fits(s.type, s.value, f"value of '{s.name}'")
        self._declare(Binding(s.name, "var" if s.mutable else "let", s.span, s.type))

    def _assign(self, s: A.Assign) -> None:
        self._e(s.value)
        b = self._lookup(s.name)
        if b is None:
            self._undefined(s.name, s.span)
        elif b.kind != "var":
            what = {"let": "a let binding; declare it with 'var' to assign it",
                    "param": "a parameter", "for": "a loop variable",
                    "err": "the error of a recover block"}[b.kind]
            self.error(f"cannot assign to '{s.name}': it is {what}", s.span, f"'{s.name}' is defined at {b.span}")
        if s.op != "=":
            self._binop_literals(s.op[0], None, s.value, s.span)

    def _expr_stmt(self, s: A.ExprStmt) -> None:
        self._e(s.expr)

    def _cond(self, e: A.Expr, what: str) -> None:
        self._e(e)
        lt = literal_type(e)
        if lt is not None and lt != "bool":
            self.error(f"{what} must be bool, not {lt}", e.span)

    def _if(self, s: A.If) -> None:
        for cond, body in s.branches:
            self._cond(cond, "condition")
            self._block(body)
        if s.orelse is not None:
            self._block(s.orelse)

    def _while(self, s: A.While) -> None:
        self._cond(s.cond, "condition")
        self.loops += 1
        self._block(s.body)
        self.loops -= 1

    def _for(self, s: A.For) -> None:
        self._e(s.iter)
        lt = literal_type(s.iter)
        if lt is not None and lt != "list":
            self.error(f"for loops iterate over a list, not {lt}", s.iter.span)
        self.loops += 1
        self._name_ok(s.var, s.span)
        self.scopes.append({s.var: Binding(s.var, "for", s.span)})
        self._block(s.body)
        self.scopes.pop()
        self.loops -= 1

    def _break(self, s: A.Break | A.Continue) -> None:
        if self.loops == 0:
            word = "break" if isinstance(s, A.Break) else "continue"
            where = " (a parallel branch is not part of the enclosing loop)" if self.in_branch else ""
            self.error(f"'{word}' outside a loop{where}", s.span)

    def _return(self, s: A.Return) -> None:
        if not self.in_proc:
            self.error("'return' outside a proc or operation", s.span)
        elif self.in_branch:
            self.error("'return' inside a parallel branch", s.span, "a branch ends at its closing brace")
        if s.value is not None:
            self._e(s.value)

    def _fail(self, s: A.Fail) -> None:
        self._e(s.message)

    def _assert(self, s: A.Assert) -> None:
        self._cond(s.cond, "assert condition")
        if s.message is not None:
            self._e(s.message)

    def _try(self, s: A.Try) -> None:
        self._block(s.body)
        self._name_ok(s.err, s.span)
        self.scopes.append({s.err: Binding(s.err, "err", s.span)})
        self._block(s.recover)
        self.scopes.pop()

    def _step(self, s: A.Step) -> None:
        self._e(s.name)
        lt = literal_type(s.name)
        if lt is not None and lt != "str":
            self.error(f"step name must be str, not {lt}", s.name.span)
        self._block(s.body)

    def _parallel(self, s: A.Parallel) -> None:
        saved = (self.loops, self.in_branch)
        self.loops, self.in_branch = 0, True
        for br in s.branches:
            self._block(br.body)
        self.loops, self.in_branch = saved

    # -- expressions ------------------------------------------------------------------
    def _undefined(self, name: str, span: A.Span) -> None:
        sig = self.sigs.get(name)
        if sig is not None:
            self.error(f"'{name}' is a {sig.kind}, not a value; call it as {name}(...)", span)
            return
        if self.top_level and name in self.globals and name not in self.defined_globals:
            self.error(f"'{name}' is used before its definition", span,
                       f"'{name}' is defined at {self.globals[name].span}")
            return
        dym = did_you_mean(name, self._visible())
        self.error(f"undefined name '{name}'" + (f"; did you mean '{dym}'?" if dym else ""), span)

    def _e(self, e: A.Expr) -> None:
        t = type(e)
        if t is A.Name:
            if self._lookup(e.id) is None:  # type: ignore[union-attr]
                self._undefined(e.id, e.span)  # type: ignore[union-attr]
        elif t is A.Call:
            self._call(e)  # type: ignore[arg-type]
        elif t is A.Binary:
            self._e(e.left)  # type: ignore[union-attr]
            self._e(e.right)  # type: ignore[union-attr]
            self._binop_literals(e.op, e.left, e.right, e.span)  # type: ignore[union-attr]
        elif t is A.Unary:
            self._e(e.operand)  # type: ignore[union-attr]
            lt = literal_type(e.operand)  # type: ignore[union-attr]
            if lt is not None:
                if e.op == "not" and lt != "bool":  # type: ignore[union-attr]
                    self.error(f"'not' needs a bool, not {lt}", e.span)
                elif e.op == "-" and lt not in _NUM:  # type: ignore[union-attr]
                    self.error(f"unary '-' needs a number, not {lt}", e.span)
        elif t is A.ListExpr:
            for x in e.items:  # type: ignore[union-attr]
                self._e(x)
        elif t is A.RecordExpr:
            seen: set[str] = set()
            for k, v in e.fields:  # type: ignore[union-attr]
                if k in seen:
                    self.error(f"duplicate field '{k}' in record", v.span)
                seen.add(k)
                self._e(v)
        elif t is A.Index:
            self._e(e.obj)  # type: ignore[union-attr]
            self._e(e.index)  # type: ignore[union-attr]
            lt = literal_type(e.obj)  # type: ignore[union-attr]
            if lt is not None and lt not in ("list", "str", "record"):
                self.error(f"cannot index a {lt}", e.span)
        elif t is A.Field:
            self._e(e.obj)  # type: ignore[union-attr]
            lt = literal_type(e.obj)  # type: ignore[union-attr]
            if lt is not None and lt not in ("record", "pose"):
                self.error(f"a {lt} has no fields", e.span)
            elif lt == "record":
                names = [k for k, _ in e.obj.fields]  # type: ignore[union-attr]
                if e.name not in names:  # type: ignore[union-attr]
                    self.error(f"record has no field '{e.name}'; available: {', '.join(names)}", e.span)  # type: ignore[union-attr]

    def _binop_literals(self, op: str, left: A.Expr | None, right: A.Expr, span: A.Span) -> None:
        lt = literal_type(left) if left is not None else None
        rt = literal_type(right)
        if op in ("and", "or"):
            for x in (lt, rt):
                if x is not None and x != "bool":
                    self.error(f"'{op}' needs bools, not {x}", span)
                    return
            return
        ok = _ARITH_OK.get(op)
        if ok is None or lt is None or rt is None:
            return
        if (lt, rt) not in ok:
            self.error(f"unsupported operand types for '{op}': {lt} and {rt}", span)

    def _call(self, c: A.Call) -> None:
        for a in c.args:
            self._e(a)
        for k in c.kwargs:
            self._e(k.value)
        if self._lookup(c.func) is not None:
            self.error(f"'{c.func}' is a variable, not a proc", c.span)
            return
        sig = self.sigs.get(c.func)
        if sig is None:
            dym = did_you_mean(c.func, self.sigs)
            procs = sorted(n for n, s in self.sigs.items() if s.kind in ("proc", "operation"))
            hint = "available abilities: " + ", ".join(sorted(self.registry))
            if procs:
                hint += "\navailable procs: " + ", ".join(procs)
            self.error(f"unknown proc or ability '{c.func}'" + (f"; did you mean '{dym}'?" if dym else ""),
                       c.span, hint)
            return
        self.check_args(sig, c.args, c.kwargs, c.span)

    def check_args(self, sig: Signature, args: Sequence[A.Expr], kwargs: Sequence[A.Kwarg], span: A.Span) -> None:
        what = f"{sig.kind} '{sig.name}'"
        if sig.variadic:
            if kwargs:
                self.error(f"{what} takes no keyword arguments", kwargs[0].span)
            return
        params = sig.params
        if len(args) > len(params):
            self.error(f"{what} takes {len(params)} argument{'s' if len(params) != 1 else ''}, got {len(args)}",
                       span, "signature: " + _sig_text(sig))
            return
        given: dict[str, Any] = {p.name: a for p, a in zip(params, args, strict=False)}
        names = [p.name for p in params]
        for k in kwargs:
            if k.name not in names:
                dym = did_you_mean(k.name, names)
                self.error(f"{what} has no parameter '{k.name}'" + (f"; did you mean '{dym}'?" if dym else ""),
                           k.span, "signature: " + _sig_text(sig))
            elif k.name in given:
                self.error(f"{what} got parameter '{k.name}' twice", k.span)
            else:
                given[k.name] = k.value
        missing = [p.name for p in params if p.required and p.name not in given]
        if missing:
            self.error(f"{what} is missing argument{'s' if len(missing) > 1 else ''} "
                       + ", ".join(f"'{m}'" for m in missing), span, "signature: " + _sig_text(sig))
        for p in params:
            if p.name in given:
                self._literal_fits(p.type, given[p.name], f"argument '{p.name}' of {sig.name}")


def _sig_text(sig: Signature) -> str:
    ps = ", ".join(f"{p.name}: {p.type}" + ("" if p.required else " = ...") for p in sig.params)
    return f"{sig.name}({ps}) -> {sig.result}"


def check(unit: Unit, registry: AbilityRegistry = REGISTRY) -> None:
    """Raise `PLCheckErrors` (all errors, first one as message) if `unit` is not valid."""
    errors = Checker(unit, registry).run()
    if errors:
        raise PLCheckErrors(errors)
