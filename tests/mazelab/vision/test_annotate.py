"""The vision check's picture: captions in strips of their own, never over the maze."""

from __future__ import annotations

import numpy as np
import pytest

from mazelab.vision.annotate import LINE_PX, MARGIN_PX, STRIP_GRAY, captioned
from mazelab.vision.types import Detection

FOUND = Detection(True, 40.0, 50.0, (14, 0), 1.0)


def split(out: np.ndarray, picture: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(the strip above, the strip below) of `out` round `picture`, which must be whole."""
    rows = picture.shape[0]
    tops = [i for i in range(out.shape[0] - rows + 1) if np.array_equal(out[i : i + rows], picture)]
    assert tops, "the picture is not in the output unchanged: a caption was drawn over it"
    return out[: tops[0]], out[tops[0] + rows :]


def test_captions_sit_in_strips_and_leave_the_picture_as_it_was() -> None:
    picture = np.random.default_rng(0).integers(0, 256, (240, 320, 3), dtype=np.uint8)
    out = captioned(picture, {"disc": FOUND, "blob": Detection.not_found()})
    assert out.shape[1] == 320, "the caption strips changed the picture's width"
    above, below = split(out, picture)
    assert above.shape[0] == 2 * LINE_PX + MARGIN_PX, "not a line for each detection"
    assert below.shape[0] == 2 * LINE_PX + MARGIN_PX, "not the two legend lines"
    for name, strip in (("above", above), ("below", below)):
        assert (strip != STRIP_GRAY).any(), f"no text in the strip {name} the picture"


def test_nothing_found_means_no_legend() -> None:
    picture = np.zeros((100, 120, 3), np.uint8)
    above, below = split(captioned(picture, {"disc": Detection.not_found()}), picture)
    assert above.shape[0] == LINE_PX + MARGIN_PX, f"{above.shape[0]} rows for one caption"
    assert below.shape[0] == 0, "a legend for marks that were not drawn"


@pytest.mark.parametrize("width_px", [64, 120, 160, 320, 512])
def test_captions_fit_the_picture_at_any_width(width_px: int) -> None:
    picture = np.full((48, width_px, 3), STRIP_GRAY, np.uint8)
    out = captioned(picture, {"disc": FOUND})
    inked = np.flatnonzero((out != STRIP_GRAY).any(axis=(0, 2)))
    assert inked.size, "no caption drawn"
    assert inked.max() < width_px - MARGIN_PX / 2, (
        f"text reaches column {inked.max()} of a {width_px}-px picture"
    )
