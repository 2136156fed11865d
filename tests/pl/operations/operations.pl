proc move_to(robot: str, target: pose) {
    let state = get_cell_state()
    let trajectory = plan_trajectory(state, robot, target)
    execute_trajectory(robot, trajectory)
}
proc move_linear(robot: str, target: pose) {
    execute_trajectory(robot, plan_linear(get_cell_state(), robot, target))
}
operation place(robot: str, gripper: str, part: str, grasp: pose) {
    let target = part_assembly_pose(part) * grasp
    let above = target * translate(z: -60 mm)
    move_to(robot, above)
    move_linear(robot, target)
    gripper_open(gripper, part)
    move_linear(robot, above)
    print("placed", part, "above z =", above.z)
}
place(robot: "ur_right", gripper: "g1", part: "B", grasp: pose())  # expect: placed B above z = -0.06
---
operation unload(jig: str, part: str) {
    spawn_part(part, jig)
    print("unloaded", part, "from", jig)
}
program "profiles ABDC" {
    step "op1 unload A" {
        unload(jig: "jig_a", part: "A")  # expect: unloaded A from jig_a
    }
}
---
operation op(x: int) {
}
op(x: "no")  # error: "argument 'x' of op must be int, not str"
---
operation op() {
}
op(1)  # error: "operation 'op' takes 0 arguments, got 1"
---
operation fails() {
    fail "cannot grasp"  # error: "cannot grasp"
}
program "p" {
    step "s" {
        fails()
    }
}
---
program "a" {
}
program "b" {  # error: "more than one program"
}
---
program "runs last" {
    print("program")
}
print("top level first")
# the top-level statements run first, then the program
# expect: top level first
# expect: program
---
program "locals" {
    let x = 1
    var y = 2
    y += x
    print(y)  # expect: 3
}
---
program noquotes {  # error: "unexpected"
}
