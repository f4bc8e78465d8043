"""Draw what vision sees: the fitted grid, cell labels, the detected disc."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from mazelab.errors import DeviceError
from mazelab.vision.types import Calibration, Detection

GRID_COLOUR = (0, 200, 255)
DISC_COLOUR = (60, 60, 255)
TEXT_COLOUR = (120, 255, 120)
FLOOR_COLOUR = (255, 200, 60)


def annotate(
    frame: np.ndarray,
    calibration: Calibration,
    detections: dict[str, Detection],
    labels: bool = True,
) -> np.ndarray:
    """A BGR copy of the frame with the grid, every cell's (row, col) (with `labels`) and
    each found detection's disc and floor point (no text over the frame beyond the cells':
    `captioned` names the detections)."""
    image = cv2.cvtColor(frame, cv2.COLOR_GRAY2BGR)
    steps = 1 if calibration.lens.is_pinhole else 12  # a lens bends the lines: draw curves
    ts = [t / steps for t in range(steps + 1)]
    rows, cols = float(calibration.rows), float(calibration.cols)
    lines = [[(float(k), rows * t) for t in ts] for k in range(calibration.cols + 1)]
    lines += [[(cols * t, float(j)) for t in ts] for j in range(calibration.rows + 1)]
    for floor_points in lines:
        points = np.round([calibration.to_image(x, y) for x, y in floor_points]).astype(np.int32)
        cv2.polylines(image, [points], False, GRID_COLOUR, 1, cv2.LINE_AA)
    scale = max(0.22, calibration.pixels_per_cell() / 95)
    for r in range(calibration.rows if labels else 0):
        for c in range(calibration.cols):
            u, v = calibration.to_image(c + 0.08, r + 0.35)
            cv2.putText(
                image, f"{r},{c}", _pt((u, v)), cv2.FONT_HERSHEY_PLAIN, scale, TEXT_COLOUR, 1
            )
    radius = round(calibration.disc_radius_px())
    for i, det in enumerate(detections.values()):
        if not det.found:
            continue
        cv2.circle(image, _pt((det.u, det.v)), radius + 2 * i, DISC_COLOUR, 1, cv2.LINE_AA)
        cv2.drawMarker(image, _pt((det.u, det.v)), DISC_COLOUR, cv2.MARKER_CROSS, 6, 1)
        # the disc is on top of the robot: its floor point, which names the cell, lies
        # toward the camera's nadir (parallax)
        floor = calibration.to_image(*calibration.disc_floor_point(det.u, det.v))
        cv2.line(image, _pt((det.u, det.v)), _pt(floor), FLOOR_COLOUR, 1, cv2.LINE_AA)
        cv2.circle(image, _pt(floor), 2, FLOOR_COLOUR, -1, cv2.LINE_AA)
    return image


LEGEND = ("circle: the disc on the robot's top", "dot: the floor point below it (the cell)")


def captioned(image: np.ndarray, detections: dict[str, Detection]) -> np.ndarray:
    """`image` between two dark strips: each detection's name, cell and confidence above it
    ("not found" for one that is not), what the marks mean below — so that no text covers
    the maze, at any resolution."""
    above = [
        f"{name}: {det.cell} ({det.confidence:.2f})" if det.found else f"{name}: not found"
        for name, det in detections.items()
    ]
    below = list(LEGEND) if any(det.found for det in detections.values()) else []
    width = image.shape[1]
    return np.vstack([_strip(above, width, DISC_COLOUR), image, _strip(below, width, FLOOR_COLOUR)])


CAPTION_FONT = cv2.FONT_HERSHEY_PLAIN
LINE_PX, MARGIN_PX = 15, 6  # a caption line's height; the space round the strip's text
STRIP_GRAY = 32  # the strips' background
SMALLEST_SCALE = 0.7  # below this the plain font is hard to read: the line is split instead


def _strip(lines: list[str], width: int, colour: tuple[int, int, int]) -> np.ndarray:
    """A dark band of `width` px holding `lines`, each made to fit (`_fitted`)."""
    fitted = [piece for text in lines for piece in _fitted(text, width - 2 * MARGIN_PX)]
    height = LINE_PX * len(fitted) + (MARGIN_PX if fitted else 0)
    strip = np.full((height, width, 3), STRIP_GRAY, np.uint8)
    for i, (text, scale) in enumerate(fitted):
        origin = (MARGIN_PX, LINE_PX * (i + 1))
        cv2.putText(strip, text, origin, CAPTION_FONT, scale, colour, 1, cv2.LINE_AA)
    return strip


def _fitted(text: str, width_px: int) -> list[tuple[str, float]]:
    """(piece, font scale) lines that `text` takes within `width_px`: the largest scale to
    1.0 that fits, down to SMALLEST_SCALE; past that, split at the middle space."""
    scale = 1.0
    while scale > SMALLEST_SCALE and _text_px(text, scale) > width_px:
        scale = round(scale - 0.05, 2)
    if _text_px(text, scale) <= width_px or " " not in text:
        return [(text, scale)]
    spaces = [i for i, ch in enumerate(text) if ch == " "]
    cut = min(spaces, key=lambda i: abs(i - len(text) / 2))
    return _fitted(text[:cut], width_px) + _fitted(text[cut + 1 :], width_px)


def _text_px(text: str, scale: float) -> int:
    """How wide OpenCV draws `text` at `scale`, in pixels."""
    (width, _), _ = cv2.getTextSize(text, CAPTION_FONT, scale, 1)
    return int(width)


def _pt(p: tuple[float, float]) -> tuple[int, int]:
    return round(p[0]), round(p[1])


def write_image(path: Path, image: np.ndarray) -> None:
    """Write `image` as a PNG (or whatever `path`'s suffix names); DeviceError if it cannot."""
    if not cv2.imwrite(str(path), image):
        raise DeviceError(f"field '--out': cannot write {path}")


def annotated_jpeg(
    frame: np.ndarray,
    calibration: Calibration | None,
    detection: Detection | None,
    quality: int = 85,
    labels: bool = True,
) -> bytes:
    """JPEG bytes of `frame` annotated as `annotate` does, cropped to the maze and
    `captioned` (the whole frame alone before the calibration exists) — the web view's
    camera picture."""
    if calibration is None:
        image = frame
    else:
        seen = {} if detection is None else {"seen": detection}
        image = annotate(frame, calibration, seen, labels)
        x0, x1, y0, y1 = calibration.search_region()  # the maze and a margin, not the room
        margin = round(calibration.pixels_per_cell() / 2)
        image = image[max(0, y0 - margin) : y1 + margin, max(0, x0 - margin) : x1 + margin]
        image = captioned(image, seen)
    ok, encoded = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        raise DeviceError("the camera frame could not be encoded as JPEG")
    return bytes(encoded.tobytes())
