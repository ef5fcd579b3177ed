"""The simulated world: the paper's 3-DOF vessels behind an ArduPilot-Rover-compatible
MAVLink vehicle."""
