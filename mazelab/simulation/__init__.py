"""Grid-only learner runs: the paper's §4.1 experiment without a robot.

Owns the training loop over any discrete world (`training`, `gym_world`), a lean table of the
grid's transitions (`fast_grid`), the exploration floor of an ε schedule (`exploration_floor`),
named learner parameter sets (`presets`), building a learner from a name (`factory`), learners ×
seeds with common random numbers (`simulate`) and its table, CSV and curves (`report`). Imports
`learners`, `mazelab.maze` and `mazelab.envs`; never a robot, a link or a camera.
"""
