var i = 0
while i < 3 {
    print(i)
    i += 1
}
# expect: 0
# expect: 1
# expect: 2
---
for x in [1, 2, 3] {
    if x == 2 {
        continue
    }
    print(x)
}
# expect: 1
# expect: 3
---
for x in range(100) {
    if x == 2 {
        break
    }
    print(x)
}
# expect: 0
# expect: 1
---
var n = 0
while true {
    n += 1
    if n >= 4 {
        break
    }
}
print(n)  # expect: 4
---
for i in range(2) {
    for j in range(2) {
        if j == 1 {
            break
        }
        print(i, j)
    }
}
# expect: 0 0
# expect: 1 0
---
print(range(2, 8, 3))  # expect: [2, 5]
print(range(3, 0, -1))  # expect: [3, 2, 1]
---
break  # error: "'break' outside a loop"
---
proc f() {
    continue  # error: "'continue' outside a loop"
}
---
for x in 5 {  # error: "for loops iterate over a list, not int"
    print(x)
}
---
let r = {a: 1}
for x in r {  # error: "for loops iterate over a list, not record"
    print(x)
}
---
for x in [1] {
    x = 2  # error: "cannot assign to 'x': it is a loop variable"
}
---
while 1 {  # error: "condition must be bool, not int"
}
---
print(range(1, 2, 0))  # error: "step must not be zero"
---
var s = 0
for x in range(1, 101) {
    s += x
}
print(s)  # expect: 5050
---
var k = 0
while k < 3 {
    step "iteration" {
        k += 1
        if k == 2 {
            continue
        }
    }
}
print(k)  # expect: 3
