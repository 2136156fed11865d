let r = {x: 1, y: {z: "deep"}}
print(r.x)  # expect: 1
print(r.y.z)  # expect: deep
print(r["x"])  # expect: 1
print(keys(r))  # expect: ["x", "y"]
print(len(r))  # expect: 2
print(r == {x: 1, y: {z: "deep"}})  # expect: true
---
let r = {x: 1}
print(r.q)  # error: "record has no field 'q'; available: x"
---
print({a: 1}.b)  # error: "record has no field 'b'; available: a"
---
let r = {a: 1, a: 2}  # error: "duplicate field 'a'"
---
let n = 3
print(n.x)  # error: "a int has no fields"
---
print("s".x)  # error: "a str has no fields"
---
let r = {x: 1}
print(r["nope"])  # error: "record has no field \"nope\""
