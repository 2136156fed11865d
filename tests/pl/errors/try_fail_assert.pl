try {
    fail "boom"
} recover (e) {
    print(e.message, e.kind)  # expect: boom fail
}
---
try {
    let xs = [1]
    print(xs[3])
} recover (err) {
    print("caught:", err.message)  # expect: caught: index 3 out of range for a list of length 1
    print(err.kind, err.line)  # expect: runtime 9
}
---
proc risky() {
    fail "deep"
}
try {
    risky()
} recover (e) {
    print("recovered", e.message)  # expect: recovered deep
}
print("after")  # expect: after
---
try {
    try {
        fail "inner"
    } recover (e) {
        fail "outer from " + e.message
    }
} recover (e2) {
    print(e2.message)  # expect: outer from inner
}
---
assert 1 + 1 == 2, "math works"
print("ok")  # expect: ok
---
assert 1 > 2, "one is not greater"  # error: "one is not greater"
---
assert false  # error: "assertion failed"
---
assert 3  # error: "assert condition must be bool, not int"
---
let n = 3
assert n, "x"  # error: "assert condition must be bool, not int"
---
fail "stop here"  # error: "stop here"
---
fail "value " + str(42)  # error: "value 42"
---
try {
    assert false, "checked"
} recover (e) {
    print(e.kind, e.message)  # expect: assert checked
}
---
try {
    step "s1" {
        fail "in step"
    }
} recover (e) {
    print(e.step)  # expect: s1
}
---
try {
    fail "x"
} recover (e) {
    e = 1  # error: "cannot assign to 'e': it is the error of a recover block"
}
---
try {
    print(1)
}  # error: "unexpected"
---
try {
    execute_trajectory(5, [])  # error: "argument 'robot' of execute_trajectory must be str, not int"
} recover (e) {
    print(e.kind)
}
---
let robot = 5
try {
    execute_trajectory(robot, [])
} recover (e) {
    print(e.kind, e.message)  # expect: runtime argument 'robot' of execute_trajectory must be str, not int
}
---
for x in [1, 2] {
    try {
        break
    } recover (e) {
        print("wrong handler")
    }
}
fail "outside"  # error: "outside"
---
proc f() -> int {
    try {
        return 1
    } recover (e) {
        return 2
    }
}
print(f())  # expect: 1
fail "after"  # error: "after"
---
parallel {
    branch {
        try {
            execute_trajectory(5 + 0, [])
        } recover (e) {
            print("branch recovered:", e.kind)
        }
    }
    branch {
        print("other branch runs")
    }
}
# a task that raised goes to the back of the ready queue
# expect: other branch runs
# expect: branch recovered: runtime
---
proc g() {
    step "inner" {
        fail "from g"
    }
}
try {
    step "outer" {
        g()
    }
} recover (e) {
    print(e.message, e.step)  # expect: from g inner
}
step "later" {
    print("journal ok")  # expect: journal ok
}
