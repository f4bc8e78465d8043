"""Whether the grid fitted is the whole maze, in view: a grid that runs off the frame, whose
outer lines lie on flat floor (fitted a row or a column off because the real edge is out of
the frame), whose cells are far from square, or whose inner lines run between the tapes (a
fit warped onto them), is refused in one line that says what the frame showed."""

from __future__ import annotations

import math

import cv2
import numpy as np

from mazelab.errors import MazelabError
from mazelab.vision.grid_trace import GridModel

MIN_PIECE_PX = 20  # bright specks smaller than this are noise, not tape
MIN_EDGE_SHARE = 0.5  # an outer line must show an edge along at least this share of its length
EDGE_CONTRAST = 0.3
MAX_CELL_ASPECT = 1.5  # a cell this much wider than tall in the image (or taller) is no cell
MIN_ON_TAPE = 0.7  # the share of the inner lines between free cells that must show tape
TAPE_STEP_GRAY = 4.0  # a step in gray that tells a tape line from the cells beside it
SIDES = {"north": "top", "south": "bottom", "west": "left", "east": "right"}
Edges = dict[str, tuple[np.ndarray, np.ndarray]]  # the grid's sides: (start, end) [cells]


class CalibrationError(MazelabError):
    """The grid could not be found in the frame."""


def _edge_share(frame: np.ndarray, model: GridModel, start: np.ndarray, end: np.ndarray) -> float:
    """Share of the points along the floor line start → end where the image shows an edge
    (tape or a border against the floor: Michelson contrast over ±0.3 cell above
    EDGE_CONTRAST) rather than the flat floor beyond a maze."""
    along = np.linspace(0.05, 0.95, 37)[:, None]
    floor = start + along * (end - start)
    direction = (end - start) / np.linalg.norm(end - start)
    normal = np.array([-direction[1], direction[0]])
    offsets = np.linspace(-0.3, 0.3, 13)
    samples = np.stack([model.to_image(floor + normal * o) for o in offsets], axis=1)
    values = nearest_gray(frame, samples[..., 0], samples[..., 1])
    high, low = values.max(axis=1), values.min(axis=1)
    contrast = (high - low) / (high + low + 10.0)
    return float(np.mean(contrast >= EDGE_CONTRAST))


def nearest_gray(frame: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """The frame's gray at the nearest pixel of each point (clamped to the frame)."""
    height, width = frame.shape
    x = np.clip(np.rint(xs).astype(int), 0, width - 1)
    y = np.clip(np.rint(ys).astype(int), 0, height - 1)
    values: np.ndarray = frame[y, x].astype(np.float64)
    return values


def check_in_view(
    frame: np.ndarray, model: GridModel, mask: np.ndarray, rows: int, cols: int
) -> None:
    """Refuse a grid that is not all in view, or whose outer lines lie on flat floor (a
    grid fitted a row or a column off, because the real edge is out of the frame)."""
    edges = {
        "north": (np.array([0.0, 0.0]), np.array([cols * 1.0, 0.0])),
        "south": (np.array([0.0, rows * 1.0]), np.array([cols * 1.0, rows * 1.0])),
        "west": (np.array([0.0, 0.0]), np.array([0.0, rows * 1.0])),
        "east": (np.array([cols * 1.0, 0.0]), np.array([cols * 1.0, rows * 1.0])),
    }
    _refuse_edges_out_of_frame(frame.shape, model, mask, edges, rows, cols)
    _refuse_edges_on_floor(frame, model, mask, edges, rows, cols)
    _refuse_cells_not_square(model, edges, rows, cols)


def on_tape_share(frame: np.ndarray, model: GridModel, blocked: np.ndarray) -> float | None:
    """Of the points along the grid's inner lines (five a cell side) between two free cells
    (`blocked`: rows × cols booleans, the grid as the model maps it; a cube hides the tape
    round it), the share brighter than the cell centres on both sides (tape) rather than
    running between the tapes; None when no such side is left."""
    rows, cols = blocked.shape
    along = np.linspace(0.1, 0.9, 5)
    vertical = [
        (x, y + a) for x in range(1, cols) for y in range(rows)
        if not (blocked[y, x - 1] or blocked[y, x]) for a in along
    ]  # fmt: skip
    horizontal = [
        (x + a, y) for y in range(1, rows) for x in range(cols)
        if not (blocked[y - 1, x] or blocked[y, x]) for a in along
    ]  # fmt: skip
    if not vertical and not horizontal:
        return None
    points = np.array(vertical + horizontal, np.float64)
    across = np.array([[0.5, 0.0]] * len(vertical) + [[0.0, 0.5]] * len(horizontal))
    on, before, after = (
        nearest_gray(frame, *model.to_image(at).T)
        for at in (points, points - across, points + across)
    )
    return float(np.mean(on > np.maximum(before, after) + TAPE_STEP_GRAY))


def check_lines_on_tape(frame: np.ndarray, model: GridModel, blocked: np.ndarray) -> float | None:
    """`on_tape_share`; refuse a grid whose inner lines run between the tapes: a grid warped
    onto the tape, whose crossings agree with it where they were traced and nowhere else
    (`blocked`: the maze's cubes, rows × cols booleans, as the model maps the grid)."""
    share = on_tape_share(frame, model, blocked)
    if share is not None and share < MIN_ON_TAPE:
        rows, cols = blocked.shape
        raise CalibrationError(
            f"the fitted grid's inner lines lie on the tape along only {100 * share:.0f}% of "
            f"their length between free cells (allowed: at least {100 * MIN_ON_TAPE:.0f}%), so "
            f"it is not the maze's grid: is it a {rows}x{cols} maze, and is the whole grid in "
            "view?"
        )
    return share


def _refuse_cells_not_square(model: GridModel, edges: Edges, rows: int, cols: int) -> None:
    """Refuse a grid whose cells show far from square: a maze's cells are square on the
    floor, and a camera looking down shows them nearly so, but a grid of the wrong shape —
    the map's rows × cols fitted to a maze turned 90° — stretches them."""
    lengths = {}
    for name, (start, end) in edges.items():
        ends = model.to_image(np.stack([start, end]))
        lengths[name] = float(np.linalg.norm(ends[1] - ends[0]))
    wide = (lengths["north"] + lengths["south"]) / (2 * cols)
    tall = (lengths["west"] + lengths["east"]) / (2 * rows)
    aspect = wide / max(tall, 1e-9)
    if not 1 / MAX_CELL_ASPECT <= aspect <= MAX_CELL_ASPECT:
        shape = "wide as tall" if aspect > 1 else "tall as wide"
        raise CalibrationError(
            f"a grid of {rows}x{cols} cells fits the tape only with cells "
            f"{max(aspect, 1 / aspect):.2f} times as {shape} (allowed: up to "
            f"{MAX_CELL_ASPECT}; a maze's cells are square): is it a {rows}x{cols} maze?"
        )


def _refuse_edges_out_of_frame(
    shape: tuple[int, ...], model: GridModel, mask: np.ndarray, edges: Edges, rows: int, cols: int
) -> None:
    """Refuse a grid whose edges run past the frame: the maze is partly out of view, or (no
    tape runs off the frame there) the fit is bad."""
    height, width = shape
    north_start, north_end = edges["north"]
    ends_px = model.to_image(np.stack([north_start, north_end]))
    cell_px = float(np.linalg.norm(ends_px[1] - ends_px[0])) / float(north_end[0])
    if not 1.0 <= cell_px <= math.hypot(width, height) / max(rows, cols):
        raise CalibrationError(  # no grid of this shape fits the frame: not the maze's grid
            f"the grid fitted is not the maze's ({cell_px:.0f} px a cell in the {width}x"
            f"{height} frame); {_runs_off(mask, rows, cols)}"
        )
    out_share = {}
    for name, (start, end) in edges.items():
        along = np.linspace(0, 1, 41)[:, None]
        image = model.to_image(start + along * (end - start))
        outside = (image[:, 0] < 1) | (image[:, 0] > width - 2)
        outside |= (image[:, 1] < 1) | (image[:, 1] > height - 2)
        out_share[name] = float(outside.mean())
    if max(out_share.values()) == 0:
        return
    worst = max(out_share.values())  # name the edges mostly out, not those a corner clips
    cut = [name for name, share in out_share.items() if share >= min(0.25, worst)]
    verb = "edges are" if len(cut) > 1 else "edge is"
    where = " and ".join(SIDES[name] for name in cut)
    # tape cut by the frame fades within a few pixels of its side (the top-hat's reach, the
    # blur): tape that far from a side runs off it. A quarter cell, since the fade grows
    # with the tape's width in pixels (about 6 px of a 1280x720 frame, 43 px a cell)
    touching = _sides_touched(mask, margin_px=max(2, math.ceil(cell_px / 4)))
    if not any(SIDES[name] in touching for name in cut):  # the maze is in view: a bad fit
        raise CalibrationError(
            f"the grid fitted runs past the {where} of the frame, but no tape does "
            f"(the tape seen spans {_tape_extent(mask)} of the {width}x{height} frame): "
            f"too few pixels a cell or too faint to fit, or not a {rows}x{cols} maze; bring "
            "the camera closer or light the maze better, or check the maze file"
        )
    raise CalibrationError(
        f"the grid's {' and '.join(cut)} {verb} not in view (past the {where} of the "
        "frame): move or widen the camera so the whole maze shows"
    )


def _refuse_edges_on_floor(
    frame: np.ndarray, model: GridModel, mask: np.ndarray, edges: Edges, rows: int, cols: int
) -> None:
    """Refuse a grid whose outer line lies on flat floor: the grid found is not the whole
    maze (fitted a row or a column off)."""
    for name, (start, end) in edges.items():
        share = _edge_share(frame, model, start, end)
        if share < MIN_EDGE_SHARE:
            raise CalibrationError(
                f"the fitted grid's {name} edge lies on flat floor along "
                f"{100 * (1 - share):.0f}% of its length, so the grid found is not the whole "
                f"maze; {_runs_off(mask, rows, cols)}"
            )


def _runs_off(mask: np.ndarray, rows: int, cols: int) -> str:
    """What the tape shows of a maze the grid found is not: the frame's sides it runs off,
    and the maze's edges that are then out of view, or else what else might pass for it."""
    touching = _sides_touched(mask)
    cut = [f"{side} edge" for side, image_side in SIDES.items() if image_side in touching]
    seen = (
        f"tape runs off the {', '.join(sorted(touching))} of the frame" if touching
        else "no tape runs off the frame"
    )  # fmt: skip
    guess = f" (is the {' and '.join(cut)} out of view?)" if cut else (
        f" (is it a {rows}x{cols} maze, or does glare or a lit edge beside it pass for tape?)"
    )  # fmt: skip
    return seen + guess


def _tape_extent(mask: np.ndarray) -> str:
    """The bounding box of the tape pieces longer than a speck, as "x a-b, y c-d px"."""
    count, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    pieces = [k for k in range(1, count) if stats[k, cv2.CC_STAT_AREA] >= MIN_PIECE_PX]
    if not pieces:
        return "nothing"
    x0 = min(int(stats[k, cv2.CC_STAT_LEFT]) for k in pieces)
    y0 = min(int(stats[k, cv2.CC_STAT_TOP]) for k in pieces)
    x1 = max(int(stats[k, cv2.CC_STAT_LEFT] + stats[k, cv2.CC_STAT_WIDTH]) for k in pieces)
    y1 = max(int(stats[k, cv2.CC_STAT_TOP] + stats[k, cv2.CC_STAT_HEIGHT]) for k in pieces)
    return f"x {x0}-{x1 - 1}, y {y0}-{y1 - 1} px"


def _sides_touched(mask: np.ndarray, margin_px: int = 2, min_px: int = 4) -> set[str]:
    """The frame's sides that tape (pieces longer than a speck) reaches."""
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    pieces = [k for k in range(1, count) if stats[k, cv2.CC_STAT_AREA] >= MIN_PIECE_PX]
    mask = np.isin(labels, pieces)
    sides = {
        "top": mask[:margin_px],
        "bottom": mask[-margin_px:],
        "left": mask[:, :margin_px],
        "right": mask[:, -margin_px:],
    }
    return {name for name, part in sides.items() if np.count_nonzero(part) >= min_px}
