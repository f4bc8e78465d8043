"""The live slot across processes: what the run writes into shared memory is what the view's
process reads — frame, detection, calibration, status — and the run never waits for it."""

from __future__ import annotations

import multiprocessing
from typing import Any

import numpy as np

from mazelab.view.shared_feed import COPY_EVERY_S, SharedFeedReader, SharedFeedWriter
from mazelab.vision.types import Calibration, Detection


def _calibration() -> Calibration:
    homography = np.array([[30.0, 0.5, 20.0], [0.2, 29.0, 15.0], [0.0, 0.0, 1.0]])
    return Calibration(6, 6, 0.1, homography, (512, 480), rms_px=0.2, points=49)


def _read_in_child(name: str, results: Any) -> None:
    reader = SharedFeedReader(name)
    look, calibration = reader.look, reader.calibration
    assert look is not None
    assert calibration is not None
    results.put((look.number, look.frame.sum(), look.detection, calibration.rows, reader.status))
    reader.close()


def test_a_look_status_and_calibration_reach_another_process() -> None:
    writer = SharedFeedWriter()
    try:
        frame = np.arange(480 * 512, dtype=np.uint32).reshape(480, 512).astype(np.uint8)
        calibration = _calibration()
        assert calibration.disc_on_grid.any()  # a cached per-pixel mask the block cannot hold
        writer.calibration = calibration
        writer.publish_frame(frame)
        writer.publish_detection(Detection(True, 100.5, 200.25, (3, 4), 0.9))
        writer.set_status("stopped", "interrupted; continue with: mazelab run --resume x")
        results = multiprocessing.get_context("spawn").Queue()
        child = multiprocessing.get_context("spawn").Process(
            target=_read_in_child, args=(writer.name, results)
        )
        child.start()
        number, total, detection, rows, status = results.get(timeout=60)
        child.join(timeout=10)
        assert child.exitcode == 0, "the reading process failed"
    finally:
        writer.close()
    assert number == 1
    assert total == int(frame.sum()), "the frame arrived changed"
    assert detection == Detection(True, 100.5, 200.25, (3, 4), 0.9)
    assert rows == 6
    assert status == "stopped"


def test_frames_are_copied_out_at_most_every_copy_interval() -> None:
    writer = SharedFeedWriter()
    reader = SharedFeedReader(writer.name)
    try:
        for k in range(50):  # a run's looks, faster than COPY_EVERY_S apart
            writer.publish_frame(np.full((48, 64), k, np.uint8))
            writer.publish_detection(Detection.not_found())
        look = reader.look
        assert look is not None, "nothing was copied out"
        assert look.number == 1, f"looks within {COPY_EVERY_S} s of the first were copied out"
        assert writer.look is not None, "the run's own slot is empty"
        assert writer.look.number == 50, "the run's own slot lags"
        writer.set_status("finished")  # the end is always shared, with the newest look
        final = reader.look
        assert final is not None
        assert final.number == 50
        assert int(final.frame[0, 0]) == 49
        assert reader.status == "finished"
    finally:
        reader.close()
        writer.close()
