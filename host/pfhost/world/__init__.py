"""The world: scenarios, the arena with its light source, the vehicle and its photodiodes."""
