# unload: a part instance appears in its input jig.
#
# In the twin the part is created in `jig` (the simulator and the planner then know it);
# on hardware the backend confirms that the operator or loader has presented it.
#   jig: the input jig id; part: the part id.
operation unload(jig: str, part: str) {
    spawn_part(part, jig)
}
