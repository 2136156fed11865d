parallel {
    branch {
        print("left")  # expect: left
    }
    branch {
        print("right")  # expect: right
    }
}
print("joined")  # expect: joined
---
var a = 0
var b = 0
parallel {
    branch "L" {
        execute_trajectory("ur_left", [])
        a = 1
    }
    branch "R" {
        b = 2
    }
}
print(a, b)  # expect: 1 2
---
parallel {
    branch "slow" {
        execute_trajectory("ur_left", [])
        print("slow done")
    }
    branch "fast" {
        print("fast done")
    }
}
# expect: fast done
# expect: slow done
---
let shared = 10
parallel {
    branch {
        let local = shared + 1
        print(local)  # expect: 11
    }
    branch {
        let local = shared + 2
        print(local)  # expect: 12
    }
}
---
parallel {
    branch "ok" {
        execute_trajectory("ur_left", [])
        print("never")
    }
    branch "bad" {
        fail "gripper jammed"  # error: "gripper jammed"
    }
}
---
try {
    parallel {
        branch "L" {
            execute_trajectory("ur_left", [])
            print("not printed: cancelled")
        }
        branch "R" {
            fail "collision"
        }
    }
} recover (e) {
    print(e.message, e.branch)  # expect: collision branch 2 'R'
}
---
proc f() -> int {
    parallel {
        branch {
            return 1  # error: "'return' inside a parallel branch"
        }
    }
    return 0
}
---
for i in range(2) {
    parallel {
        branch {
            break  # error: "'break' outside a loop"
        }
    }
}
---
parallel {
    branch {
        parallel {
            branch {
                print("a")
            }
            branch {
                print("b")
            }
        }
    }
    branch {
        print("c")
    }
}
# tasks run in the order they became ready: the inner branches after "c"
# expect: c
# expect: a
# expect: b
---
parallel {
    print("x")  # error: "unexpected"
}
---
proc work(robot: str) {
    step "move " + robot {
        execute_trajectory(robot, [])
    }
}
parallel {
    branch {
        work("ur_left")
    }
    branch {
        work("ur_right")
    }
}
print("both")  # expect: both
