"""AIS over Zenoh: simulated transponders and real receivers feeding one decoder."""
