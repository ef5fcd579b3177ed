"""The simulated world: the paper's 3-DOF vessels and an ArduPilot-Rover-compatible MAVLink vehicle."""
