"""The harness: runs a scenario through the three processes (or their cores in one process),
records it, scores it and draws it. Nothing in the three process packages imports it."""
