# Long calls, lists, records and headers: the formatter breaks them one element per line
# (see tests/test_pl_frontend.py for the exact layouts); these cases also run.
proc describe(robot: str, gripper: str, jig: str, part: str, part_pose: list, grasp: list, approach_distance: number = 0.06) -> str {
    return robot + "/" + gripper + "/" + jig + "/" + part + " " + str(len(part_pose) + len(grasp)) + " " + str(approach_distance)
}
print(describe(robot: "ur_right", gripper: "gripper", jig: "jig_a", part: "A", part_pose: [0.25, 0.3, 0.78, 0, 0, 0], grasp: [0, 0, 0.1, 0, 0, 0]))  # expect: ur_right/gripper/jig_a/A 12 0.06
---
let cell = {robots: ["ur_left", "ur_right"], jigs: {a: [0.25, 0.3, 0.78], b: [0.55, 0.3, 0.78], c: [0.85, 0.3, 0.78]}, feeders: ["feeder_m5"]}
print(len(cell.jigs.c))  # expect: 3
print(cell.robots[1])  # expect: ur_right
---
let matrix = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [2.0, 2.0, 2.0, 2.0]]
print(len(matrix))  # expect: 5
---
# comments next to wrapped arguments stay next to them
proc total(first: number, # the first
    # own line before second
    second: number,
    third: number # the third
) -> number {
    return first + second + third
}
print(total(1, # one
    2,
    # three comes last
    3))  # expect: 6
let r = { # opening
    a: [1, # inner list
        2], b: 3
    # before the closing brace
}
print(r.a[1] + r.b)  # expect: 5
---
# a header that is too long, a default that is a long call, a long condition call
proc within(value: number, low_limit_of_the_range: number, high_limit_of_the_range: number) -> bool {
    return value >= low_limit_of_the_range and value <= high_limit_of_the_range
}
if within(value: 0.5, low_limit_of_the_range: 0.0, high_limit_of_the_range: 1.0) and within(0.2, 0.1, 0.3) {
    print("inside")  # expect: inside
}
var acc = 0
for x in [100000, 200000, 300000, 400000, 500000, 600000, 700000, 800000, 900000, 1000000, 1100000] {
    acc += x
}
print(acc)  # expect: 6600000
---
proc long_name_for_a_proc_with_one_parameter_that_cannot_fit_anywhere_at_all_on_a_single_line(x: number) {
    print(x)
}
long_name_for_a_proc_with_one_parameter_that_cannot_fit_anywhere_at_all_on_a_single_line(4)  # expect: 4
