# fasten: drive the screw on the screwdriver into the hole of `fastener`.
#
# `hole_pose` is the hole [m], cell frame, its +z the approach axis pointing out of the
# hole (`approach`, the same axis as a unit vector in the cell frame). The bit's TCP at the
# hole is the hole pose turned half a turn about x (tool +z into the hole); the bit comes
# in along the approach axis over `approach_distance` [m], drives up to `torque` [N*m] and
# retreats along the axis.
#   robot, screwdriver: resource ids; fastener: the fastener id.
import "motion.pl"

operation fasten(robot: str, screwdriver: str, fastener: str, hole_pose: pose, approach: list, approach_distance: number, torque: number) {
    let tcp = hole_pose * rotate(rx: 180 deg)
    let above = shifted(tcp, approach, approach_distance)
    move_free(robot, above)
    move_linear(robot, tcp)
    screwdriver_drive(screwdriver, fastener, torque)
    move_linear(robot, above)
}
