let a = 1
var b = 2
b = b + a
print(a, b)  # expect: 1 3
---
let a = 1
a = 2  # error: "cannot assign to 'a': it is a let binding"
---
let a = 1
let a = 2  # error: "duplicate definition of 'a'"
---
if true {
    let x = 1
    let x = 2  # error: "'x' is already defined in this scope"
}
---
let x = 1
if true {
    let x = 2
    print(x)  # expect: 2
}
print(x)  # expect: 1
---
if true {
    let inner = 1
}
print(inner)  # error: "undefined name 'inner'"
---
print(undefined_thing)  # error: "undefined name 'undefined_thing'"
---
let counter = 1
print(countr)  # error: "did you mean 'counter'"
---
y = 3  # error: "undefined name 'y'"
---
let n: int = "x"  # error: "value of 'n' must be int, not str"
---
let n: float = 3
print(n)  # expect: 3
---
let n: intt = 3  # error: "unknown type 'intt'; did you mean 'int'"
---
proc f() -> int {
    return 1
}
let v: str = f()  # error: "'v' must be str, not int"
---
var total = 0
proc add(n: int) {
    total += n
}
add(2)
add(3)
print(total)  # expect: 5
---
proc f() -> int {
    return later
}
let later = 7
print(f())  # expect: 7
---
proc f() -> int {
    return later2  # error: "'later2' is used before its definition"
}
print(f())
let later2 = 7
---
print(early)  # error: "'early' is used before its definition"
let early = 1
---
let q = 1
proc g() {
    q = 2  # error: "cannot assign to 'q': it is a let binding"
}
