"""Studies: many independent runs, executed locally or on Ray, compared with statistics.

Owns a study's plan (settings × learners × seeds), its worker, the executors (a local process
pool; Ray when the `cluster` extra is installed), aggregation with 95% intervals, the report, and
`reproduce` (the paper's experiments: Fig. 5 on the grid, Figs. 7–12 on the twin). Imports
`mazelab.runs`, `mazelab.simulation` and reaches the twin only through the backend registry.
"""
