"""IR, line and touch sensors against the geometry they should see."""

from __future__ import annotations

import math

from mazelab.directions import Direction
from mazelab.maze.model import INCH_M
from twin.ir_probe import front_detection_rate, place_facing_cube
from twin.params import load_robot_params
from twin.world import TwinWorld

READINGS = 500


def detection_rate(world: TwinWorld) -> float:
    return front_detection_rate(world, READINGS)


def test_smooth_cube_two_inches_ahead_is_detected(smooth_world: TwinWorld) -> None:
    place_facing_cube(smooth_world, 2.0)
    rate = detection_rate(smooth_world)
    assert rate >= 0.99, f"smooth cube at 2 in detected in only {rate:.1%} of readings"


def test_nothing_is_detected_at_five_inches(smooth_world: TwinWorld) -> None:
    place_facing_cube(smooth_world, 5.0)
    assert detection_rate(smooth_world) == 0.0


def test_rough_cube_is_missed_more_often_than_smooth(
    smooth_world: TwinWorld, rough_world: TwinWorld
) -> None:
    """Two-proportion z-test at 2.5 inches, fixed seed."""
    place_facing_cube(smooth_world, 2.5)
    place_facing_cube(rough_world, 2.5)
    smooth_miss = 1 - detection_rate(smooth_world)
    rough_miss = 1 - detection_rate(rough_world)
    pooled = (smooth_miss + rough_miss) / 2
    z = (rough_miss - smooth_miss) / math.sqrt(2 * pooled * (1 - pooled) / READINGS)
    assert z > 3.0, f"rough misses {rough_miss:.1%} vs smooth {smooth_miss:.1%} (z = {z:.1f})"


def test_side_and_back_sensors_see_the_borders(smooth_world: TwinWorld) -> None:
    """Side and back sensors see the borders beside and behind the robot, not free cells."""
    smooth_world.place_robot((3, 0), Direction.N)
    reading = smooth_world.read_ir()
    assert reading.detected[3], "the left (west) sensor should see the border"
    assert not reading.detected[1], "the right (east) neighbour is free"
    assert not reading.detected[2], "the back (south) neighbour is free"
    smooth_world.place_robot((6, 0), Direction.N)  # the south-west corner
    reading = smooth_world.read_ir()
    assert reading.detected[2], "the back sensor should see the south border"
    assert reading.detected[3], "the left sensor should see the west border"


def test_ir_rays_meet_the_same_surfaces_without_the_robot(smooth_world: TwinWorld) -> None:
    """The IR casts in a copy of the maze without the robot: in the physics client, robot and
    all, the same rays hit the same bodies at the same fractions and normals — the robot
    never blocks its own rays — over poses beside borders, cubes and open floor."""
    ir = smooth_world.ir
    poses = [((3, 0), Direction.N), ((6, 0), Direction.E), ((0, 5), Direction.S)]
    poses += [((2, 2), Direction.W), ((4, 3), Direction.N)]
    met = 0
    for cell, heading in poses:
        smooth_world.place_robot(cell, heading, (0.01, -0.008), 0.1)
        x, y, yaw = smooth_world.robot.pose()
        hits_without, _ = ir._cast(x, y, yaw)
        ir.physics = smooth_world.physics
        try:
            hits_with, _ = ir._cast(x, y, yaw)
        finally:
            ir.physics = smooth_world.ray_scene.physics
        robot = smooth_world.robot.body_id
        assert all(h[0] != robot for h in hits_with), f"a ray hit the robot at {cell}"
        met += sum(h[0] >= 0 for h in hits_with)
        for k, (a, b) in enumerate(zip(hits_with, hits_without, strict=True)):
            assert a[2:] == b[2:], f"ray {k} at {cell}: {a} with the robot, {b} without"
            if a[0] >= 0:
                name_with = smooth_world.physics.getBodyInfo(a[0])
                name_without = ir.physics.getBodyInfo(b[0])
                assert name_with == name_without, f"ray {k} at {cell} met another body"
    assert met >= 36, f"only {met} rays met anything: the poses test too little"


def test_ir_reading_is_noise_free_when_noise_is_off() -> None:
    from twin.ir_probe import probe_maze
    from twin.world import TwinConfig

    world = TwinWorld(probe_maze(), TwinConfig(noise_scale=0.0))
    try:
        place_facing_cube(world, 2.0)
        assert len({world.read_ir().counts for _ in range(20)}) == 1
    finally:
        world.close()


def test_line_sensor_sees_a_line_only_when_over_one(smooth_world: TwinWorld) -> None:
    params = load_robot_params()
    smooth_world.place_robot((4, 1), Direction.N)
    assert smooth_world.read_line().detected == (False, False, False), "cell centre: floor only"
    over = smooth_world.maze.cell_size_m / 2 - params.line.forward_m
    smooth_world.place_robot((4, 1), Direction.N, offset_m=(0.0, over))
    reading = smooth_world.read_line()
    assert reading.detected == (True, True, True), f"over the tape: {reading}"
    assert min(reading.counts) > params.line.threshold_counts


def test_touch_fires_when_driven_into_a_cube(smooth_world: TwinWorld) -> None:
    smooth_world.place_robot((1, 1), Direction.N)
    assert not smooth_world.read_touch()
    smooth_world.robot.set_commands(0.6, 0.6)
    fired_at = None
    for tick in range(300):
        smooth_world.step()
        if smooth_world.read_touch():
            fired_at = tick
            break
    assert fired_at is not None, "the bumper never closed against the cube"
    _x, y, _ = smooth_world.true_pose()
    face_y = smooth_world.maze.cell_centre_m((0, 1))[1] - smooth_world.maze.cell_size_m / 2
    assert face_y - y < 2.6 * INCH_M, "touch fired before the bumper reached the cube"
