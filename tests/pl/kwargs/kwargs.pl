proc move(robot: str, speed: float = 0.5, blend: float = 0.0) {
    print(robot, speed, blend)
}
move("ur_left")  # expect: ur_left 0.5 0.0
move("ur_left", 1.0)  # expect: ur_left 1.0 0.0
move(robot: "ur_right", blend: 2.0)  # expect: ur_right 0.5 2.0
move("a", blend: 1.5, speed: 0.1)  # expect: a 0.1 1.5
---
proc f(a: int, b: int = 2) {
}
f(1, c: 3)  # error: "proc 'f' has no parameter 'c'"
---
proc f(robot: str) {
}
f(robt: "x")  # error: "did you mean 'robot'"
---
proc f(a: int) {
}
f(1, a: 2)  # error: "got parameter 'a' twice"
---
proc f(a: int, b: int) {
}
f(a: 1, 2)  # error: "positional argument after keyword argument"
---
proc f(a: int = 1, b: int) {  # error: "parameter 'b' without default follows one with a default"
}
---
let k = 1
proc f(a: int = k) {  # error: "default of parameter 'a' must be a constant"
}
---
proc f(a: str = 5) {  # error: "default of parameter 'a' must be str, not int"
}
---
proc f(p: pose = pose(z: 1)) -> float {
    return p.z
}
print(f())  # expect: 1.0
---
print(round(2.567, digits: 2))  # expect: 2.57
---
print(len(x: [1, 2]))  # expect: 2
---
print(1, sep: ",")  # error: "builtin 'print' takes no keyword arguments"
