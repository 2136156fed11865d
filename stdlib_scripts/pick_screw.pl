# pick_screw: take a screw of model `screw_model` (e.g. M5x20) from a feeder onto the
# screwdriver's bit.
#
# `feeder_pose` is the TCP pose at the feeder's pick point [m], cell frame; the bit comes in
# and leaves along the tool axis over `approach_distance` [m].
#   robot, screwdriver, feeder: resource ids.
import "motion.pl"

operation pick_screw(
    robot: str,
    screwdriver: str,
    feeder: str,
    screw_model: str,
    feeder_pose: pose,
    approach_distance: number,
) {
    let above = backed_off(feeder_pose, approach_distance)
    move_free(robot, above)
    move_linear(robot, feeder_pose)
    screwdriver_pick(screwdriver, feeder, screw_model)
    move_linear(robot, above)
}
