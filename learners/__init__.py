"""Tabular reinforcement learners; they know nothing of mazes, robots or I/O."""
