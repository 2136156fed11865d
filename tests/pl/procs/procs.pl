proc add(a: int, b: int) -> int {
    return a + b
}
print(add(2, 3))  # expect: 5
---
proc greet(name: str) {
    print("hello " + name)
}
greet("robot")  # expect: hello robot
print(greet("x"))
# expect: hello x
# expect: none
---
proc early(n: int) -> str {
    if n > 0 {
        return "positive"
    }
    return "other"
}
print(early(1), early(-1))  # expect: positive other
---
proc f(a: int) {
}
f(1, 2)  # error: "proc 'f' takes 1 argument, got 2"
---
proc f(a: int, b: int) {
}
f(1)  # error: "proc 'f' is missing argument 'b'"
---
proc f(a: int) {
}
f("x")  # error: "argument 'a' of f must be int, not str"
---
proc f(a: int) {
}
let s = "x"
f(s)  # error: "argument 'a' of f must be int, not str"
---
proc f() {
}
proc f() {  # error: "duplicate definition of 'f'"
}
---
proc len(x) {  # error: "cannot define 'len': it is a builtin"
}
---
proc f(a, a) {  # error: "duplicate parameter 'a'"
}
---
return 1  # error: "'return' outside a proc"
---
proc f() {
}
print(f)  # error: "'f' is a proc, not a value"
---
let v = 3
v(1)  # error: "'v' is a variable, not a proc"
---
proc outer() -> int {
    return inner() * 2
}
proc inner() -> int {
    return 21
}
print(outer())  # expect: 42
---
proc f(p: pose) -> float {
    return p.z
}
print(f(pose(z: 2)))  # expect: 2.0
---
proc f(x: number) -> number {
    return x * 2
}
print(f(2), f(1.5))  # expect: 4 3.0
---
proc f(xs: list) -> int {
    var n = 0
    for x in xs {
        if x > 1 {
            return n
        }
        n += 1
    }
    return -1
}
print(f([0, 1, 5, 7]))  # expect: 2
print(f([]))  # expect: -1
---
proc f(x: nosuchtype) {  # error: "unknown type 'nosuchtype'"
}
---
proc f() -> int {
    return "x"  # error: "the result of f must be int, not str"
}
---
proc f(s: str) -> int {
    return s  # error: "the result of f must be int, not str"
}
print(f("a"))
---
proc f() -> int {
}  # error: "the result of f must be int, not none"
print(f())
---
proc f() -> pose {
    return pose(z: 1)
}
print(f().z)  # expect: 1.0
