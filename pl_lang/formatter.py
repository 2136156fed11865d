"""The PL formatter: canonical layout from the AST, keeping comments and blank lines.

Layout: four-space indentation, one statement per line, `{` at the end of the line that
opens a block, `} elif c {` / `} else {` on the closing line, minimal parentheses, one
blank line around top-level procs, operations and programs, single blank lines kept
where the source had them. Comments are taken from the source text and put back before
the statement that followed them, or at the end of the line they ended.
`parse(format_source(x)) == parse(x)` (spans aside).
"""

from __future__ import annotations

from dataclasses import dataclass

from pl_lang import ast as A
from pl_lang.parser import parse

INDENT = "    "
_PREC = {"or": 1, "and": 2, "==": 4, "!=": 4, "<": 4, "<=": 4, ">": 4, ">=": 4,
         "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_ESC = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t", "\r": "\\r", "\0": "\\0"}


@dataclass(frozen=True)
class Comment:
    line: int
    text: str
    own_line: bool


def scan_comments(text: str) -> list[Comment]:
    """Comments of a PL source (a `#` outside string literals, to the end of the line)."""
    out: list[Comment] = []
    for n, line in enumerate(text.splitlines(), 1):
        in_str = False
        i = 0
        while i < len(line):
            c = line[i]
            if in_str:
                if c == "\\":
                    i += 1
                elif c == '"':
                    in_str = False
            elif c == '"':
                in_str = True
            elif c == "#":
                out.append(Comment(n, line[i:].rstrip(), not line[:i].strip()))
                break
            i += 1
    return out


def quote(s: str) -> str:
    return '"' + "".join(_ESC.get(c, c) for c in s) + '"'


def fmt_num(n: A.Num) -> str:
    m = str(n.magnitude) if isinstance(n.magnitude, int) else repr(n.magnitude)
    return f"{m} {n.unit}" if n.unit else m


def _prec(e: A.Expr) -> int:
    if isinstance(e, A.Binary):
        return _PREC[e.op]
    if isinstance(e, A.Unary):
        return 3 if e.op == "not" else 7
    return 9


def expr(e: A.Expr) -> str:
    """Canonical text of an expression."""
    if isinstance(e, A.Num):
        return fmt_num(e)
    if isinstance(e, A.Str):
        return quote(e.value)
    if isinstance(e, A.Bool):
        return "true" if e.value else "false"
    if isinstance(e, A.NoneLit):
        return "none"
    if isinstance(e, A.Name):
        return e.id
    if isinstance(e, A.ListExpr):
        return "[" + ", ".join(expr(x) for x in e.items) + "]"
    if isinstance(e, A.RecordExpr):
        return "{" + ", ".join(f"{k}: {expr(v)}" for k, v in e.fields) + "}"
    if isinstance(e, A.Unary):
        u = e
        need = 3 if u.op == "not" else 7
        inner = _wrap(u.operand, need)
        return f"not {inner}" if u.op == "not" else f"-{inner}"
    if isinstance(e, A.Binary):
        b = e
        p = _PREC[b.op]
        if p == 4:  # comparisons do not chain
            return f"{_wrap(b.left, 5)} {b.op} {_wrap(b.right, 5)}"
        return f"{_wrap(b.left, p)} {b.op} {_wrap(b.right, p + 1)}"
    if isinstance(e, A.Index):
        return f"{_wrap(e.obj, 8)}[{expr(e.index)}]"
    if isinstance(e, A.Field):
        return f"{_wrap(e.obj, 8)}.{e.name}"
    if isinstance(e, A.Call):
        c = e
        args = [expr(a) for a in c.args] + [f"{k.name}: {expr(k.value)}" for k in c.kwargs]
        return f"{c.func}(" + ", ".join(args) + ")"
    raise TypeError(f"not an expression: {e!r}")


def _wrap(e: A.Expr, need: int) -> str:
    s = expr(e)
    return f"({s})" if _prec(e) < need else s


def end_line(s: A.Item) -> int:
    """Last source line of a statement or definition."""
    for attr in ("orelse", "recover", "body"):
        b = getattr(s, attr, None)
        if isinstance(b, A.Block):
            return b.span.end_line
    if isinstance(s, A.If):
        return s.branches[-1][1].span.end_line
    if isinstance(s, A.Parallel) and s.branches:
        return s.branches[-1].body.span.end_line
    return s.span.end_line


class _Out:
    def __init__(self) -> None:
        self.lines: list[tuple[int, str, int | None, bool]] = []  # indent, text, src line, closing

    def add(self, indent: int, text: str, src: int | None, closing: bool = False) -> None:
        self.lines.append((indent, text, src, closing))


class Formatter:
    def __init__(self, source: str) -> None:
        self.src_lines = source.splitlines()
        self.out = _Out()

    def _blank_between(self, a: int, b: int) -> bool:
        return any(not self.src_lines[i - 1].strip() for i in range(a + 1, b) if 0 < i <= len(self.src_lines))

    def items(self, items: tuple[A.Item, ...], indent: int, top: bool) -> None:
        prev: A.Item | None = None
        for it in items:
            if prev is not None:
                big = top and (isinstance(it, A.ProcDef | A.Program) or isinstance(prev, A.ProcDef | A.Program))
                if big or self._blank_between(end_line(prev), it.span.line):
                    self.out.add(0, "", None)
            self.item(it, indent)
            prev = it

    def block(self, head: str, b: A.Block, indent: int, line: int, tail: bool = True) -> None:
        self.out.add(indent, head + " {", line)
        self.items(b.stmts, indent + 1, False)
        if tail:
            self.out.add(indent, "}", b.span.end_line, True)

    def item(self, s: A.Item, ind: int) -> None:
        o = self.out
        ln = s.span.line
        if isinstance(s, A.Import):
            o.add(ind, f"import {quote(s.path)}", ln)
        elif isinstance(s, A.ProcDef):
            p = s
            params = ", ".join(
                prm.name + (f": {prm.type}" if prm.type else "") + (f" = {expr(prm.default)}" if prm.default is not None else "")
                for prm in p.params)
            res = f" -> {p.result}" if p.result else ""
            self.block(f"{p.kind} {p.name}({params}){res}", p.body, ind, ln)
        elif isinstance(s, A.Program):
            self.block(f"program {quote(s.name)}", s.body, ind, ln)
        elif isinstance(s, A.Let):
            lt = s
            typ = f": {lt.type}" if lt.type else ""
            o.add(ind, f"{'var' if lt.mutable else 'let'} {lt.name}{typ} = {expr(lt.value)}", ln)
        elif isinstance(s, A.Assign):
            o.add(ind, f"{s.name} {s.op} {expr(s.value)}", ln)
        elif isinstance(s, A.ExprStmt):
            o.add(ind, expr(s.expr), ln)
        elif isinstance(s, A.If):
            f = s
            for i, (cond, body) in enumerate(f.branches):
                if i == 0:
                    self.block(f"if {expr(cond)}", body, ind, ln, tail=False)
                else:
                    self.block(f"}} elif {expr(cond)}", body, ind, cond.span.line, tail=False)
            last = f.branches[-1][1]
            if f.orelse is not None:
                self.block("} else", f.orelse, ind, f.orelse.span.line, tail=False)
                last = f.orelse
            o.add(ind, "}", last.span.end_line, True)
        elif isinstance(s, A.While):
            self.block(f"while {expr(s.cond)}", s.body, ind, ln)
        elif isinstance(s, A.For):
            self.block(f"for {s.var} in {expr(s.iter)}", s.body, ind, ln)
        elif isinstance(s, A.Break):
            o.add(ind, "break", ln)
        elif isinstance(s, A.Continue):
            o.add(ind, "continue", ln)
        elif isinstance(s, A.Return):
            v = s.value
            o.add(ind, "return" if v is None else f"return {expr(v)}", ln)
        elif isinstance(s, A.Fail):
            o.add(ind, f"fail {expr(s.message)}", ln)
        elif isinstance(s, A.Assert):
            a = s
            o.add(ind, f"assert {expr(a.cond)}" + (f", {expr(a.message)}" if a.message is not None else ""), ln)
        elif isinstance(s, A.Try):
            tr = s
            self.block("try", tr.body, ind, ln, tail=False)
            self.block(f"}} recover ({tr.err})", tr.recover, ind, tr.recover.span.line)
        elif isinstance(s, A.Step):
            self.block(f"step {expr(s.name)}", s.body, ind, ln)
        elif isinstance(s, A.Parallel):
            par = s
            o.add(ind, "parallel {", ln)
            for br in par.branches:
                head = "branch" + (f" {quote(br.name)}" if br.name is not None else "")
                self.block(head, br.body, ind + 1, br.span.line)
            o.add(ind, "}", end_line(par) + 1 if par.branches else ln, True)
        else:  # pragma: no cover
            raise TypeError(f"not a statement: {s!r}")


def _merge(lines: list[tuple[int, str, int | None, bool]], comments: list[Comment]) -> str:
    own = [c for c in comments if c.own_line]
    trailing = {c.line: c for c in comments if not c.own_line}
    out: list[str] = []
    oi = 0
    used: set[int] = set()
    for indent, text, src, closing in lines:
        if src is not None:
            while oi < len(own) and own[oi].line < src:
                out.append(INDENT * (indent + (1 if closing else 0)) + own[oi].text)
                oi += 1
            for ln in sorted(k for k in trailing if k < src and k not in used):
                out.append(INDENT * (indent + (1 if closing else 0)) + trailing[ln].text)
                used.add(ln)
        line = INDENT * indent + text if text else ""
        if src is not None and src in trailing and src not in used:
            line += "  " + trailing[src].text
            used.add(src)
        out.append(line)
    rest = [c for c in own[oi:]] + [c for k, c in sorted(trailing.items()) if k not in used]
    for c in sorted(rest, key=lambda c: c.line):
        out.append(c.text)
    while out and not out[-1].strip():
        out.pop()
    return "\n".join(out) + "\n"


def format_module(mod: A.Module, source: str = "") -> str:
    """Canonical text of a module; comments and blank lines come from `source`."""
    f = Formatter(source)
    f.items(mod.items, 0, True)
    return _merge(f.out.lines, scan_comments(source) if source else [])


def format_source(text: str, file: str = "<string>") -> str:
    """Parse and format PL text (raises `PLSyntaxError`)."""
    return format_module(parse(text, file), text)
