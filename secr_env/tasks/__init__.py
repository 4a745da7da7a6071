"""Tasks: target sampling and quantities on top of the simulation layer."""
