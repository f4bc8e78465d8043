"""Which way the maze lies in the frame. A camera mounted turned, or a webcam that mirrors its
image, shows the same tape grid, and a grid fitted to it names every cell wrongly, with full
confidence. The cubes tell: each hides the tape along its cell's sides, so the tape segments
that show dim are matched against the maze's map in each way the grid could lie."""

from __future__ import annotations

import logging

import numpy as np

from mazelab.vision.grid_trace import GridModel
from mazelab.vision.grid_view import CalibrationError, nearest_gray
from mazelab.vision.types import AS_MAPPED

log = logging.getLogger(__name__)
DECISIVE_SCORE = 0.3  # a way the cubes match this well (0.5: every hidden segment dimmer)
CLEAR_LEAD = 0.1  # and by this much more than any other way: it is the maze's
ALONG = np.linspace(0.25, 0.75, 7)  # sample points along a segment, clear of the crossings
ACROSS = np.linspace(-0.12, 0.12, 7)  # and across it (cells): the tape's brightest there


class WayUnknownError(CalibrationError):
    """The grid fits the frame turned 90°, but nothing tells which way it is turned."""


# fitted floor point (x east, y south, cells) -> the map's: x' = A x + t, t in (cols, rows)
Affine = tuple[np.ndarray, np.ndarray]


def symmetries(rows: int, cols: int, fitted: tuple[int, int] | None = None) -> dict[str, Affine]:
    """Every way a grid fitted to the tape as `fitted` (rows, cols; the map's by default)
    shows the rows × cols maze. The map's shape: as mapped, turned 180°, mirrored either way;
    a square grid also turned 90° either way and mirrored across either diagonal. A maze that
    is not square, fitted cols × rows: those last four alone."""
    fitted_rows, fitted_cols = fitted or (rows, cols)
    if (fitted_rows, fitted_cols) not in ((rows, cols), (cols, rows)):
        raise ValueError(f"a {fitted_rows}x{fitted_cols} grid cannot show a {rows}x{cols} maze")
    n, m = float(fitted_cols), float(fitted_rows)
    ways: dict[str, tuple[list[list[int]], list[float]]] = {}
    if (fitted_rows, fitted_cols) == (rows, cols):
        ways |= {
            AS_MAPPED: ([[1, 0], [0, 1]], [0, 0]),
            "turned 180°": ([[-1, 0], [0, -1]], [n, m]),
            "mirrored left to right": ([[-1, 0], [0, 1]], [n, 0]),
            "mirrored top to bottom": ([[1, 0], [0, -1]], [0, m]),
        }
    if (fitted_rows, fitted_cols) == (cols, rows):  # the fitted x runs along the map's y
        ways |= {
            "turned 90° clockwise": ([[0, 1], [-1, 0]], [0, n]),
            "turned 90° counter-clockwise": ([[0, -1], [1, 0]], [m, 0]),
            "mirrored across its diagonal": ([[0, 1], [1, 0]], [0, 0]),
            "mirrored across its other diagonal": ([[0, -1], [-1, 0]], [m, n]),
        }
    return {name: (np.array(a, float), np.array(t, float)) for name, (a, t) in ways.items()}


def orientation(
    frame: np.ndarray, model: GridModel, blocked: np.ndarray, fitted: tuple[int, int] | None = None
) -> tuple[str, Affine]:
    """The way the frame shows the maze whose cubes are `blocked` (rows × cols booleans), and
    its affine from the floor of the grid fitted as `fitted` (rows, cols; the map's by
    default, or cols × rows for a maze that is not square turned 90°) to the map's: as
    mapped unless another way matches the cubes clearly better. CalibrationError, in one
    line, when no way matches them well (not this maze), or two ways but not the mapped one
    alike (a layout that looks the same turned). Without cubes, as mapped; a grid fitted
    turned 90° is then refused (nothing tells which way)."""
    rows, cols = blocked.shape
    fitted_rows, fitted_cols = fitted or (rows, cols)
    ways = symmetries(rows, cols, (fitted_rows, fitted_cols))
    if not _hidden(blocked).any():
        if AS_MAPPED in ways:
            return AS_MAPPED, ways[AS_MAPPED]  # no cubes inside the grid: nothing tells the way
        raise WayUnknownError(
            f"the frame shows the {rows}x{cols} maze turned 90° ({fitted_rows} rows of "
            f"{fitted_cols} cells), and without the maze's cubes nothing tells which way: "
            "mount the camera with the maze's north at the top of the frame"
        )
    brightness = _segment_brightness(frame, model, fitted_rows, fitted_cols)
    shape = (fitted_rows, fitted_cols)
    scores = {
        name: _match(brightness, _hidden(_seen_as(blocked, *way, shape)))
        for name, way in ways.items()
    }
    ranked = sorted(scores, key=lambda name: -scores[name])
    best, second = ranked[0], ranked[1]
    said = f"best: {best} {scores[best]:.2f} of 0.50, {second} {scores[second]:.2f}"
    if scores[best] < DECISIVE_SCORE:
        raise CalibrationError(
            f"the cubes in view match the maze's map in no way the grid could lie ({said}): "
            "is it this maze's file?"
        )
    mapped = scores.get(AS_MAPPED)
    if mapped is not None and mapped >= scores[best] - CLEAR_LEAD:
        return AS_MAPPED, ways[AS_MAPPED]
    if scores[best] - scores[second] >= CLEAR_LEAD:
        log.info("the frame shows the maze %s (the cubes match %.2f of 0.50 so, %s)",
                 best, scores[best], _mapped_text(mapped))  # fmt: skip
        return best, ways[best]
    raise CalibrationError(
        f"the cubes in view match the maze's map turned or mirrored, but not one way alone "
        f"({said}; {_mapped_text(mapped)}): the layout looks alike both ways; "
        "mount the camera with the maze's north at the top of the frame"
    )


def _mapped_text(score: float | None) -> str:
    return "the grid runs across the map" if score is None else f"as mapped {score:.2f}"


def _seen_as(
    blocked: np.ndarray, a: np.ndarray, t: np.ndarray, fitted: tuple[int, int]
) -> np.ndarray:
    """The map's cubes where the grid fitted as `fitted` (rows, cols) has them, the frame
    showing the maze that way."""
    rows, cols = fitted
    r, c = np.mgrid[0:rows, 0:cols]
    centres = np.stack([c.ravel() + 0.5, r.ravel() + 0.5], axis=1) @ a.T + t
    mapped_c = np.floor(centres[:, 0]).astype(int)
    mapped_r = np.floor(centres[:, 1]).astype(int)
    seen: np.ndarray = blocked[mapped_r, mapped_c].reshape(rows, cols)
    return seen


def _hidden(blocked: np.ndarray) -> np.ndarray:
    """Whether each inner tape segment borders a cube: the rows − 1 inner horizontal lines'
    segments, then the cols − 1 inner vertical lines', flattened."""
    across = blocked[:-1, :] | blocked[1:, :]
    down = blocked[:, :-1] | blocked[:, 1:]
    return np.concatenate([across.ravel(), down.ravel()])


def _segment_brightness(frame: np.ndarray, model: GridModel, rows: int, cols: int) -> np.ndarray:
    """Each inner tape segment's brightness (the median along it of the brightest across it),
    in `_hidden`'s order."""
    along, across = np.meshgrid(ALONG, ACROSS, indexing="ij")  # (points along, across)
    r, c = np.mgrid[1:rows, 0:cols]  # horizontal line y = r, segment x in [c, c + 1]
    horizontal = np.stack(
        [c[..., None, None] + along, r[..., None, None] + across], axis=-1
    ).reshape(-1, len(ALONG), len(ACROSS), 2)
    r, c = np.mgrid[0:rows, 1:cols]  # vertical line x = c, segment y in [r, r + 1]
    vertical = np.stack([c[..., None, None] + across, r[..., None, None] + along], axis=-1).reshape(
        -1, len(ALONG), len(ACROSS), 2
    )
    points = np.concatenate([horizontal, vertical])
    image = model.to_image(points.reshape(-1, 2))
    gray = nearest_gray(frame, image[:, 0], image[:, 1]).reshape(points.shape[:3])
    brightness: np.ndarray = np.median(gray.max(axis=2), axis=1)
    return brightness


def _match(brightness: np.ndarray, hidden: np.ndarray) -> float:
    """How well the segments `hidden` are the dim ones: the chance that a hidden segment is
    dimmer than a shown one (ties half), less 0.5 — 0.5 at best, 0 for no relation."""
    dim, shown = brightness[hidden], brightness[~hidden]
    if dim.size == 0 or shown.size == 0:
        return 0.0
    below = (dim[:, None] < shown[None, :]).mean() + 0.5 * (dim[:, None] == shown[None, :]).mean()
    return float(below) - 0.5
