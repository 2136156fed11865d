# A small library imported by the tests.
let SAFE_Z = 0.3

proc double(x: number) -> number {
    return x * 2
}

proc move_to(robot: str, target: pose) {
    let state = get_cell_state()
    let trajectory = plan_trajectory(state, robot, target)
    execute_trajectory(robot, trajectory)
}
