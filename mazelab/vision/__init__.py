"""Vision: where the robot is, from the overhead camera's pixels (twin or lab).

Owns calibration from the image (tape lines traced, the lens distortion, a homography, the
camera's nadir for parallax), the detectors (the runs' local-contrast disc detector, an
earlier blob detector, the paper's scan, tracking), camera profiles (what a camera's flaws
are), camera sources and the recorder, and drawing on frames. Imports numpy, cv2, yaml,
`mazelab.maze`, `mazelab.directions` and `mazelab.state_keys` only; the twin's camera and the
lab's camera are `Camera`s defined in `twin/` and `hardware/`. `RobotLocator` is the public
entry point.
"""

from mazelab.vision.grid_view import CalibrationError
from mazelab.vision.locator import RobotLocator
from mazelab.vision.types import Calibration, Detection

__all__ = ["Calibration", "CalibrationError", "Detection", "RobotLocator"]
