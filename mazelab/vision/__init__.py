"""Vision: where the robot is, from the overhead camera's pixels (twin or lab).

Owns calibration from the image (tape lines traced, a homography, parallax), the detectors (the
paper's scan, an OpenCV blob detector, a tracking detector), camera sources and the recorder,
and drawing on frames. Imports numpy, cv2, `mazelab.maze` and `mazelab.directions` only; the
twin's camera and the lab's camera are `Camera`s defined in `twin/` and `hardware/`.
"""
