"""Vision: where the robot is, from the overhead camera's pixels (twin or lab)."""
