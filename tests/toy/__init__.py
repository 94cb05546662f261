"""A third simulator, for the tests: an ideal gas of rough spheres that never collide."""
