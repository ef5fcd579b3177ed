"""Geometry of collision risk: CPA/TCPA, each contact as a value object, the situation a ship
puts the own ship in, and the encounters in hand. The behaviours that act on them are in
``autopilot.helm``."""
