print(1)  # expect: 1
print(2.5)  # expect: 2.5
print(true, false)  # expect: true false
print(none)  # expect: none
print("hi")  # expect: hi
print(1e3)  # expect: 1000.0
print([1, 2.5, "a", true, none])  # expect: [1, 2.5, "a", true, none]
print({x: 1, y: "b"})  # expect: {x: 1, y: "b"}
print([])  # expect: []
print({})  # expect: {}
---
print(0.1 + 0.2)  # expect: 0.30000000000000004
---
let x = 12abc  # error: "unexpected"
---
print(-0)  # expect: 0
---
print([
    1,
    2,
])  # expect: [1, 2]
---
let r = {
    a: 1,
    b: 2
}
print(r)  # expect: {a: 1, b: 2}
