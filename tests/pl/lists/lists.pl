let xs = [10, 20, 30]
print(xs[0], xs[2])  # expect: 10 30
print(xs[-1])  # expect: 30
print(len(xs))  # expect: 3
print(xs + [40])  # expect: [10, 20, 30, 40]
print(append(xs, 1))  # expect: [10, 20, 30, 1]
print(xs)  # expect: [10, 20, 30]
print([[1, 2], [3]][0][1])  # expect: 2
print([0] * 3)  # expect: [0, 0, 0]
---
let xs = [1, 2]
print(xs[2])  # error: "index 2 out of range for a list of length 2"
---
let xs = [1, 2]
print(xs["a"])  # error: "list index must be int, not str"
---
let xs = [1, 2]
print(xs[true])  # error: "list index must be int, not bool"
---
let n = 5
print(n[0])  # error: "cannot index a int"
---
print(5[0])  # error: "cannot index a int"
---
print(min([3, 1, 2]), max(3, 9, 4))  # expect: 1 9
---
print(min([]))  # error: "min\(\) of an empty list"
