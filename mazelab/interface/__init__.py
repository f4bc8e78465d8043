"""The interface program (paper §3.2, Fig. 3): the loop that runs a learner on a robot.

Owns one learning step (sense, see, correct, choose, move, verify, learn, log — `loop`), the
loop's own state (`state`), the vision checks and corrections (`correction`), routes over the
cells the camera has confirmed (`routes`), the wrappers that time waits on the robot and the
camera (`timed`), the user-interface mode (`manual`) and the backend registry (`backends`) — the
only module in the core that reaches `twin/` and `hardware/`, and only lazily, when a backend is
opened. Imports `mazelab.maze`, `mazelab.link`, `mazelab.vision` and `learners`.
"""
