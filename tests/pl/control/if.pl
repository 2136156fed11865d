let x = 5
if x > 3 {
    print("big")  # expect: big
} else {
    print("small")
}
if x > 10 {
    print("huge")
} elif x > 4 {
    print("medium")  # expect: medium
} elif x > 1 {
    print("not reached")
} else {
    print("small")
}
if false {
    print("no")
}
print("end")  # expect: end
---
if 1 {  # error: "condition must be bool, not int"
    print("x")
}
---
let v = 1
if v {  # error: "condition must be bool, not int"
    print("x")
}
---
let s = "x"
if s == "x" { print("one line") }  # expect: one line
---
if true { print(1) } else { print(2) }  # expect: 1
---
if true {
    print(1)
}
else {  # error: "unexpected"
    print(2)
}
---
if true print(1)  # error: "unexpected"
