print(1 + 2 * 3)  # expect: 7
print((1 + 2) * 3)  # expect: 9
print(7 / 2)  # expect: 3.5
print(7 % 3)  # expect: 1
print(-7 % 3)  # expect: 2
print(10 - 2 - 3)  # expect: 5
print(2 * -3)  # expect: -6
print(- -4)  # expect: 4
print(1.5 * 2)  # expect: 3.0
---
print(1 / 0)  # error: "division by zero"
---
print(5 % 0)  # error: "modulo by zero"
---
let a = 1
let b = "x"
print(a + b)  # error: "unsupported operand types for '\+': int and str"
---
print(1 + "a")  # error: "unsupported operand types for '\+': int and str"
---
print("a" - "b")  # error: "unsupported operand types for '-'"
---
let s = "x"
print(-s)  # error: "unary '-' needs a number, not str"
---
print(-"x")  # error: "unary '-' needs a number"
---
var x = 10
x += 5
x -= 3
x *= 2
x /= 4
print(x)  # expect: 6.0
---
print(2 * (3 + 4) % 5)  # expect: 4
