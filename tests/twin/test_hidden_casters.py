"""The casters' 1 mm specks (`assets/robot/robot.urdf`): without a visual of its own a link is
drawn from its collision ball, which the body hides from every camera the twin has; the frames
are the same, pixel for pixel and in depth, as with the balls drawn."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M
from mazelab.vision.camera_profile import CameraProfile, load_camera_profile
from twin._pybullet import BulletClient
from twin.params import ROBOT_URDF, asset_path
from twin.world import TwinConfig, TwinWorld

SPECK = re.compile(r"<visual>\s*<geometry><box size=\"0.001 0.001 0.001\"/></geometry>.*?</visual>",
                   re.DOTALL)  # fmt: skip
CAMERAS = {
    "ideal": CameraProfile(),
    "webcam": load_camera_profile("webcam"),
    "poor": load_camera_profile("poor"),
    "tilted 10 deg": dataclasses.replace(
        CameraProfile(), tilt_deg=10, tilt_toward_deg=120, field_margin=0.15
    ).aimed_at_centre(),
}
# the cells farthest from the camera's axis, and the centre: where the body hides least
CELLS = ((14, 0), (0, 14), (0, 0), (14, 14), (7, 7))


def _balls_drawn(tmp_path: Path) -> Path:
    """The robot's URDF without the specks: the casters drawn from their collision balls."""
    source = Path(str(asset_path(ROBOT_URDF)))
    text, specks = SPECK.subn("", source.read_text())
    assert specks == 2, f"the URDF should give both casters a speck, found {specks}"
    (tmp_path / "disc.obj").write_bytes((source.parent / "disc.obj").read_bytes())
    variant = tmp_path / "robot.urdf"
    variant.write_text(text)
    return variant


@pytest.mark.parametrize("camera", list(CAMERAS))
def test_the_specks_leave_every_frame_as_the_balls_drew_it(camera: str, tmp_path: Path) -> None:
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=0, noise_scale=0.0, camera=CAMERAS[camera]))
    balls = BulletClient()
    try:
        cam, layer = world.camera, world.camera.robot_layer
        assert layer is not None
        body = int(balls.loadURDF(str(_balls_drawn(tmp_path))))
        compared = 0
        for cell in (c for c in CELLS if maze.is_free(c)):
            for heading in Direction:
                for dx in (-INCH_M, 0.0, INCH_M):
                    world.place_robot(cell, heading, offset_m=(dx, -dx))
                    x, y, _ = world.true_pose()
                    x0, x1, y0, y1 = cam.robot_window(
                        x, y, world.params.body_radius_m + 0.006, world.params.height_m
                    )
                    projection = cam._window_projection(x0, x1, y0, y1)
                    layer.sync()
                    position, orientation = layer.physics.getBasePositionAndOrientation(layer.body)
                    balls.resetBasePositionAndOrientation(body, position, orientation)
                    for joint in layer.joints:
                        angle = layer.physics.getJointState(layer.body, joint)[0]
                        balls.resetJointState(body, joint, angle)
                    size = (x1 - x0, y1 - y0)
                    specks = cam._render_with_depth(*size, projection, layer.physics)
                    drawn = cam._render_with_depth(*size, projection, balls)
                    where = f"{camera}, cell {cell}, heading {heading.name}, offset {dx:+.4f} m"
                    assert np.array_equal(specks[0], drawn[0]), f"gray differs: {where}"
                    assert np.array_equal(specks[1], drawn[1]), f"depth differs: {where}"
                    compared += 1
        assert compared >= 48, f"only {compared} poses compared"
        balls.resetBasePositionAndOrientation(body, np.add(position, (0.005, 0, 0)), orientation)
        moved = cam._render_with_depth(*size, projection, balls)
        assert not np.array_equal(specks[0], moved[0]), "the comparison sees a 5 mm move"
    finally:
        balls.close()
        world.close()
