# The paper cell's pick and place of A on ur_right while ur_left picks a screw: one
# program run unchanged by tests/sim (the MuJoCo twin) and tests/ur (two emulated arms).
proc move_to(robot: str, target: pose) {
    execute_trajectory(robot, plan_trajectory(get_cell_state(), robot, target))
}

proc move_linear(robot: str, target: pose) {
    execute_trajectory(robot, plan_linear(get_cell_state(), robot, target))
}

program "pick and place A, pick a screw meanwhile" {
    step "unload A" {
        spawn_part("A", "jig_a")
    }
    let grasp = pose(0, 0, 0.005, 180 deg, 0, 0)
    parallel {
        branch "right" {
            step "pick A" {
                let tcp = jig_part_pose("jig_a", "A") * grasp
                move_to("ur_right", translate(z: 80 mm) * tcp)
                move_linear("ur_right", tcp)
                gripper_close("gripper", "A")
                move_linear("ur_right", translate(z: 80 mm) * tcp)
            }
            step "place A" {
                let tcp = part_assembly_pose("A") * grasp
                move_to("ur_right", translate(z: 60 mm) * tcp)
                move_linear("ur_right", tcp)
                gripper_open("gripper", "A")
                move_linear("ur_right", translate(z: 60 mm) * tcp)
            }
        }
        branch "left" {
            step "pick screw" {
                let feeder = get_transform("feeder_m5", "world")
                move_to("ur_left", feeder * translate(z: -30 mm))
                move_linear("ur_left", feeder)
                screwdriver_pick("screwdriver", "feeder_m5", "M5x20")
                move_linear("ur_left", feeder * translate(z: -30 mm))
            }
        }
    }
    print("placed")
}
