"""The `ur` backend: the VM's abilities on real UR5e arms through ur_rtde, the Robotiq
socket and tool I/O; and a loopback controller emulator to test it (`abilities.ur.emulator`)."""
