# pick_screw: take the screw of `fastener` from a feeder onto the screwdriver's bit.
#
# `feeder_pose` is the TCP pose at the feeder's pick point [m], cell frame; the bit comes in
# and leaves along the tool axis over `approach_distance` [m].
#   robot, screwdriver, feeder: resource ids; fastener: the fastener id the screw is for.
import "motion.pl"

operation pick_screw(robot: str, screwdriver: str, feeder: str, fastener: str, feeder_pose: pose, approach_distance: number) {
    let above = backed_off(feeder_pose, approach_distance)
    move_free(robot, above)
    move_linear(robot, feeder_pose)
    screwdriver_pick(screwdriver, feeder, fastener)
    move_linear(robot, above)
}
