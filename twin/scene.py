"""Build the maze scene in a PyBullet client: plywood floor, tape, 2×4 borders, cubes."""

from __future__ import annotations

from dataclasses import dataclass, field

from mazelab.maze.model import INCH_M, Maze
from twin._pybullet import BulletClient, p
from twin.floor_pattern import TAPE_WIDTH_M, FloorPattern

PLYWOOD_SIDE_M = 96 * INCH_M  # two 4×8 ft sheets make an 8-foot square
PLYWOOD_THICKNESS_M = 0.5 * INCH_M
BORDER_THICKNESS_M = 1.5 * INCH_M  # a 2×4 standing on its narrow edge
BORDER_HEIGHT_M = 3.5 * INCH_M
TAPE_HEIGHT_M = 0.0002
_SHAPES_PER_BODY = 12  # PyBullet's visual shape arrays hold only a few shapes
# The maze's bodies never move: as static rigid bodies (maximal coordinates) a physics step
# skips them; as fixed-base multibodies every step visits each one (about 1 µs a cube).
STATIC_RIGID = True

FLOOR_RGBA = (0.04, 0.04, 0.04, 1.0)
TAPE_RGBA = (1.0, 1.0, 1.0, 1.0)
BORDER_RGBA = (0.62, 0.55, 0.45, 1.0)
CUBE_RGBA = (0.07, 0.07, 0.07, 1.0)
ROOM_FLOOR_RGBA = (0.25, 0.25, 0.25, 1.0)  # the lab's floor around the plywood


@dataclass
class Scene:
    """Body ids of what was built, and which IR surface each solid body has."""

    floor_id: int
    floor_side_m: float
    border_ids: list[int] = field(default_factory=list)
    cube_ids: dict[tuple[int, int], int] = field(default_factory=dict)
    surface_of_body: dict[int, str] = field(default_factory=dict)
    pattern: FloorPattern | None = None


def floor_side_m(maze: Maze) -> float:
    """Side of the square floor: 8 ft, or larger when the grid and borders need it."""
    needed = max(maze.width_m, maze.height_m) + 2 * BORDER_THICKNESS_M + 2 * INCH_M
    return max(PLYWOOD_SIDE_M, needed)


def build_scene(physics: BulletClient, maze: Maze) -> Scene:
    """Create every static body of the maze; each cube carries its obstacle's surface."""
    side = floor_side_m(maze)
    half = [side / 2, side / 2, PLYWOOD_THICKNESS_M / 2]
    floor_id = physics.createMultiBody(
        0,
        physics.createCollisionShape(p.GEOM_BOX, halfExtents=half),
        physics.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=FLOOR_RGBA),
        basePosition=[0, 0, -PLYWOOD_THICKNESS_M / 2],
        useMaximalCoordinates=STATIC_RIGID,
    )
    scene = Scene(floor_id=floor_id, floor_side_m=side, pattern=FloorPattern.for_maze(maze))
    scene.surface_of_body[floor_id] = "floor"
    room = physics.createVisualShape(
        p.GEOM_BOX,
        halfExtents=[3 * side, 3 * side, 0.001],
        rgbaColor=ROOM_FLOOR_RGBA,
    )
    physics.createMultiBody(
        0, -1, room, basePosition=[0, 0, -PLYWOOD_THICKNESS_M - 0.002],
        useMaximalCoordinates=STATIC_RIGID,
    )  # fmt: skip
    _add_tape(physics, maze)
    _add_borders(physics, maze, scene)
    _add_cubes(physics, maze, scene)
    return scene


def _add_tape(physics: BulletClient, maze: Maze) -> None:
    """Every tape strip, a few per visual-only body (fewer bodies make cheaper steps)."""
    half_w, half_h, half_tape = maze.width_m / 2, maze.height_m / 2, TAPE_WIDTH_M / 2
    z = TAPE_HEIGHT_M / 2
    strips = [
        ((half_tape, half_h + half_tape, z), (-half_w + k * maze.cell_size_m, 0.0, z))
        for k in range(maze.cols + 1)
    ]
    strips += [
        ((half_w + half_tape, half_tape, z), (0.0, -half_h + k * maze.cell_size_m, z))
        for k in range(maze.rows + 1)
    ]
    for start in range(0, len(strips), _SHAPES_PER_BODY):
        chunk = strips[start : start + _SHAPES_PER_BODY]
        visual = physics.createVisualShapeArray(
            shapeTypes=[p.GEOM_BOX] * len(chunk),
            halfExtents=[e for e, _ in chunk],
            visualFramePositions=[q for _, q in chunk],
            rgbaColors=[TAPE_RGBA] * len(chunk),
        )
        physics.createMultiBody(0, -1, visual, useMaximalCoordinates=STATIC_RIGID)


def _add_borders(physics: BulletClient, maze: Maze, scene: Scene) -> None:
    half_w, half_h, t = maze.width_m / 2, maze.height_m / 2, BORDER_THICKNESS_M
    z = BORDER_HEIGHT_M / 2
    pieces = [
        ((half_w + t, t / 2, z), (0.0, half_h + t / 2, z)),
        ((half_w + t, t / 2, z), (0.0, -half_h - t / 2, z)),
        ((t / 2, half_h, z), (half_w + t / 2, 0.0, z)),
        ((t / 2, half_h, z), (-half_w - t / 2, 0.0, z)),
    ]
    for half_extents, position in pieces:
        body = _solid_box(physics, half_extents, position, BORDER_RGBA)
        scene.border_ids.append(body)
        scene.surface_of_body[body] = "border"


def _add_cubes(physics: BulletClient, maze: Maze, scene: Scene) -> None:
    half = maze.cell_size_m / 2
    for obstacle in maze.obstacles:
        x, y = maze.cell_centre_m(obstacle.cell)
        body = _solid_box(physics, (half, half, half), (x, y, half), CUBE_RGBA)
        scene.cube_ids[obstacle.cell] = body
        scene.surface_of_body[body] = obstacle.surface


def _solid_box(
    physics: BulletClient,
    half_extents: tuple[float, float, float],
    position: tuple[float, float, float],
    rgba: tuple[float, float, float, float],
) -> int:
    col = physics.createCollisionShape(p.GEOM_BOX, halfExtents=half_extents)
    vis = physics.createVisualShape(p.GEOM_BOX, halfExtents=half_extents, rgbaColor=rgba)
    body = physics.createMultiBody(
        0, col, vis, basePosition=position, useMaximalCoordinates=STATIC_RIGID,
    )  # fmt: skip
    return int(body)
