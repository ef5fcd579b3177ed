"""The vehicle firmware stand-in: an ArduPilot Rover 4.x boat as seen over MAVLink."""
