proc move_to(robot: str, target: pose) {
    let state = get_cell_state()
    let trajectory = plan_trajectory(state, robot, target)
    execute_trajectory(robot, trajectory)
}
move_to("ur_left", pose(z: 0.1))
move_to(robot: "ur_right", target: pose())
print("checked")  # expect: checked
---
proc move_to(robot: str, target: pose) {
}
move_to(robot: "x", target: 5)  # error: "argument 'target' of move_to must be pose, not int"
---
proc move_to(robot: str, target: pose) {
}
move_to(robot: "x")  # error: "missing argument 'target'"
---
proc move_to(robot: str, target: pose) {
}
mvoe_to("x", pose())  # error: "did you mean 'move_to'"
---
proc p() {
    let t = plan_trajectory(get_cell_state(), "r")  # error: "missing argument 'target'"
}
---
proc p() {
    print(1 + "a")  # error: "unsupported operand types for '\+': int and str"
}
---
print([1] + 1)  # error: "unsupported operand types for '\+': list and int"
---
print("a" * "b")  # error: "unsupported operand types for '\*': str and str"
---
if "yes" {  # error: "condition must be bool, not str"
}
---
print(true or 0)  # error: "'or' needs bools, not int"
---
let s = "a"
print(s.x.y)  # error: "a str has no fields"
---
let true = 1  # error: "'true' is a keyword"
---
proc in() {  # error: "'in' is a keyword"
}
---
for recover in [1] {  # error: "'recover' is a keyword"
}
