"""A read-only web view of a run: live while it goes on, as a replay after it.

Owns what the browser is shown of a run folder (`folder_view`: the maze, the step log read as
it grows, the learner's greedy moves from the latest checkpoint, the run's status), what a
live run hands over without waiting (`live`: the latest camera frame, one slot, never
blocking), the web server (`server`, Starlette and uvicorn from the optional `view` extra)
and the page itself (`static/`: HTML, CSS and JavaScript, no build step, nothing fetched).
Imports `mazelab.runs` (folder names, config), `mazelab.maze`, `mazelab.simulation` (the
learner factory) and `mazelab.vision` (the frame overlay); nothing imports it but the CLI and
`mazelab.runs.run`, for the live slot.
"""
