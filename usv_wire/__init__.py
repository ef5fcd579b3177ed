"""The contracts between the processes, as code: Zenoh keys, payload schemas, the scenario file
and the Zenoh session flags every CLI shares. Each process package imports this and nothing of
the others, so the world never knows the autopilot and the autopilot never knows it is simulated.
"""
