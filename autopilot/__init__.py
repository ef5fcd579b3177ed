"""The companion-computer process: AIS tracks, COLREGs behaviours, LOS guidance and MAVLink
setpoints."""
