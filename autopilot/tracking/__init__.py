"""One track per MMSI from AIS reports: initiate, predict, gate, update, delete."""
