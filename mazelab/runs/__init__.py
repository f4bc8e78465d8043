"""A learning run on disk: its config, step log, checkpoints and resume, summary and plots.

Owns `mazelab run`'s folder (`folder`: fsynced step log, atomic JSON, folder names), the
rerunnable configuration (`config`; the twin's and the lab's settings in `settings`),
opening a run whole (`opening`), driving it with checkpoints (`run`), starting one or
resuming a folder (`launch`), the collector's settings meanwhile (`collector`), its summary
(`summary`) and the greedy path and plots it leaves behind (`report`).
Imports `mazelab.interface` (the loop it drives), `mazelab.simulation` (presets and the learner
factory), `mazelab.maze` and `mazelab.vision`.
"""
