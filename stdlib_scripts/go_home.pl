# go_home: a collision-free joint-space move of `robot` to its home `joints` [rad].
import "motion.pl"

operation go_home(robot: str, joints: list) {
    move_joints(robot, joints)
}
