let x = 1 +  # error: "unexpected end of line"
---
let = 3  # error: "unexpected '='"
---
print(1))  # error: "unexpected '\)'"
---
proc f( {  # error: "unexpected"
}
---
let x = [1, 2  # error: "unexpected"
---
let y = 1 let z = 2  # error: "unexpected 'let'"
---
let a = 1; let b = 2; print(a + b)  # expect: 3
---
x = = 2  # error: "unexpected '='"
---
let @ = 1  # error: "unexpected character '@'"
---
while { }  # error: "unexpected"
---
for in [1] {  # error: "unexpected '\['"
}
---
proc 1f() {  # error: "unexpected"
}
---
let r = {1: 2}  # error: "unexpected"
---
f(a:)  # error: "unexpected"
---
print(1,
      2,
      3)  # expect: 1 2 3
---
# only comments and blank lines

# still nothing
---
print("a") ; print("b")
# expect: a
# expect: b
---
let v = 1 # comment right after code
print(v)  # expect: 1
---
if true {
    print("x")
} else if false {  # error: "unexpected 'if'"
}
