# motion.pl: shared motion procs of the operation templates.
#
# Every pose is in the cell frame [m]; a tool pose is the pose of the robot's tool centre
# point (TCP), its +z axis pointing out of the tool towards the work.
#
#   move_free(robot, target)            plan a collision-free move to `target` and execute it
#   move_linear(robot, target)          a straight-line Cartesian move to `target`
#   move_joints(robot, joints)          a collision-free move to joint positions [rad]
#   shifted(target, direction, d)       `target` moved by `d` [m] along `direction` (cell frame)
#   backed_off(tcp, d)                  `tcp` moved back by `d` [m] along its own -z axis
proc move_free(robot: str, target: pose) {
    let state = get_cell_state()
    let trajectory = plan_trajectory(state, robot, target)
    execute_trajectory(robot, trajectory)
}

proc move_linear(robot: str, target: pose) {
    let state = get_cell_state()
    let trajectory = plan_linear(state, robot, target)
    execute_trajectory(robot, trajectory)
}

proc move_joints(robot: str, joints: list) {
    let state = get_cell_state()
    let trajectory = plan_joints(state, robot, joints)
    execute_trajectory(robot, trajectory)
}

proc shifted(target: pose, direction: list, distance: number) -> pose {
    return translate(
        x: direction[0] * distance,
        y: direction[1] * distance,
        z: direction[2] * distance,
    ) * target
}

proc backed_off(tcp: pose, distance: number) -> pose {
    return tcp * translate(z: -distance)
}
