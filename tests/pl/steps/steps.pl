step "first" {
    print("in first")  # expect: in first
}
step "second" {
    step "nested" {
        print("nested")  # expect: nested
    }
}
---
let name = "computed " + str(1)
step name {
    print(name)  # expect: computed 1
}
---
step 42 {  # error: "step name must be str, not int"
}
---
let n = 42
step n {  # error: "step name must be str, not int"
}
---
proc inside() -> int {
    step "in proc" {
        return 5
    }
}
print(inside())  # expect: 5
step "after" {
    print("ok")  # expect: ok
}
---
step "broken" {
    let xs = [1]
    print(xs[1])  # error: "index 1 out of range"
}
---
step missing_braces  # error: "unexpected"
