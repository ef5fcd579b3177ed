"""The COLREGs helm: behaviour units (one per rule or duty) give their opinions of every
candidate course and speed, and the helm combines, picks and holds (as MOOS-IvP's helm over its
IvP behaviours)."""
