let state = get_cell_state()
print(state)  # expect: {}
let t = plan_trajectory(state, "ur_left", pose(z: 0.2))
print(t)  # expect: []
print(execute_trajectory("ur_left", t))  # expect: none
print(get_robot_pose("ur_left"))  # expect: pose(0, 0, 0, 0, 0, 0)
print(jig_part_pose("jig_a", "A"))  # expect: pose(0, 0, 0, 0, 0, 0)
print(fastener_info("s1").torque)  # expect: 0.0
print(db_get("topic"))  # expect: none
db_publish("topic", {a: 1})
gripper_close("g1", "A")
gripper_open(gripper: "g1", part: "A")
screwdriver_pick("sd", "feeder", "m3")
screwdriver_drive(screwdriver: "sd", fastener: "s1", torque: 1.2)
print(get_transform("tool0", relative_to: "world"))  # expect: pose(0, 0, 0, 0, 0, 0)
sim_load_cell()
sim_render("/tmp/x.png")
spawn_part("A", "jig_a")
print(part_assembly_pose("A"), fastener_pose("s1"))  # expect: pose(0, 0, 0, 0, 0, 0) pose(0, 0, 0, 0, 0, 0)
---
exectue_trajectory("ur_left", [])  # error: "unknown proc or ability 'exectue_trajectory'; did you mean 'execute_trajectory'"
---
get_cell_state(1)  # error: "ability 'get_cell_state' takes 0 arguments, got 1"
---
plan_trajectory(get_cell_state(), "ur_left")  # error: "ability 'plan_trajectory' is missing argument 'target'"
---
plan_trajectory(get_cell_state(), "ur_left", 5)  # error: "argument 'target' of plan_trajectory must be pose, not int"
---
gripper_close(gripper: "g", prt: "A")  # error: "ability 'gripper_close' has no parameter 'prt'; did you mean 'part'"
---
screwdriver_drive("sd", "s1", torque: "high")  # error: "argument 'torque' of screwdriver_drive must be float, not str"
---
let torque = "high"
screwdriver_drive("sd", "s1", torque)  # error: "argument 'torque' of screwdriver_drive must be float, not str"
---
let robot = "ur_left"
let p = get_robot_pose(robot)
print(p.z)  # expect: 0.0
---
teleport()  # error: "unknown proc or ability 'teleport'"
