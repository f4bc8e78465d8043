"""A real camera's image flaws, applied to the twin's rendered frames: radial distortion,
defocus, uneven lighting and vignetting, exposure flicker, then (after the sensor noise)
the driver's mirroring and JPEG compression.

The camera's pose (tilt, offset, roll) is not here: it is rendered (`twin.camera`). Each flaw
is off unless its profile parameter is set; with none set a frame passes through untouched.
"""

from __future__ import annotations

import cv2
import numpy as np

from mazelab.vision.camera_profile import CameraProfile
from twin.noise import NoiseStream


def distortion_maps(
    width: int, height: int, focal_px: float, centre: tuple[float, float], k1: float, k2: float
) -> tuple[np.ndarray, np.ndarray]:
    """For each pixel of the distorted image, where in the ideal image it looks (for
    cv2.remap): the inverse of x_d = x·(1 + k1·r² + k2·r⁴), r the radius over the focal length."""
    us, vs = np.meshgrid(np.arange(width, dtype=np.float64), np.arange(height, dtype=np.float64))
    points = np.stack([us.ravel(), vs.ravel()], axis=1).reshape(-1, 1, 2)
    matrix = np.array([[focal_px, 0, centre[0]], [0, focal_px, centre[1]], [0, 0, 1]])
    coefficients = np.array([k1, k2, 0.0, 0.0])
    ideal = cv2.undistortPoints(
        points, matrix, coefficients, P=matrix,
        criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 40, 1e-6),
    ).reshape(height, width, 2)  # fmt: skip
    return ideal[..., 0].astype(np.float32), ideal[..., 1].astype(np.float32)


def light_field(width: int, height: int, gradient: float, vignetting: float) -> np.ndarray:
    """Relative exposure per pixel: falling linearly left to right by `gradient`, and by
    `vignetting` at the corners (cos⁴-like, quadratic in the radius)."""
    xs = np.linspace(0.0, 1.0, width, dtype=np.float32)
    field = np.repeat((1.0 - gradient * xs)[None, :], height, axis=0)
    if vignetting > 0:
        u = np.linspace(-1.0, 1.0, width, dtype=np.float32)[None, :]
        v = np.linspace(-1.0, 1.0, height, dtype=np.float32)[:, None]
        field = field * (1.0 - vignetting * (u * u + v * v) / 2.0)
    out: np.ndarray = field.astype(np.float32)
    return out


class CameraFlaws:
    """The image side of a CameraProfile, for frames of one size."""

    def __init__(
        self,
        profile: CameraProfile,
        focal_px: float,
        centre: tuple[float, float],
        flicker: NoiseStream,
        outside_gray: float = 0.0,
    ) -> None:
        """`focal_px` and `centre` in the render's pixels (`supersample` times the frame's);
        `outside_gray`: what a distorting lens shows beyond the rendered field."""
        self.profile = profile
        scale = profile.supersample
        width, height = profile.width_px, profile.height_px
        # the lens maps are applied to the frame once averaged down: in the frame's pixels
        focal_px /= scale
        centre = ((centre[0] + 0.5) / scale - 0.5, (centre[1] + 0.5) / scale - 0.5)
        self._outside = float(outside_gray)
        self._maps = (
            distortion_maps(width, height, focal_px, centre, profile.k1, profile.k2)
            if profile.k1 or profile.k2
            else None
        )
        self._light = (
            light_field(width, height, profile.gradient, profile.vignetting)
            if profile.gradient or profile.vignetting
            else None
        )
        self._flicker = flicker
        self.active = bool(self._maps or profile.blur_px or self._light is not None
                           or profile.flicker or scale > 1)  # fmt: skip

    def optics(self, frame: np.ndarray) -> np.ndarray:
        """The sensor's pixels (a supersampled render averaged down), then lens and light:
        distortion, defocus, lighting, flicker; 8-bit in, 8-bit out."""
        if not self.active:
            return frame
        profile = self.profile
        image: np.ndarray = frame.astype(np.float32)
        if profile.supersample > 1:
            size = (profile.width_px, profile.height_px)
            image = np.asarray(cv2.resize(image, size, interpolation=cv2.INTER_AREA))
        if self._maps is not None:
            image = np.asarray(
                cv2.remap(image, *self._maps, cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_CONSTANT, borderValue=self._outside)
            )  # fmt: skip
        if profile.blur_px:
            image = np.asarray(cv2.GaussianBlur(image, (0, 0), profile.blur_px))
        gain = 1.0
        if profile.flicker:
            gain += profile.flicker * (2.0 * self._flicker.uniform() - 1.0)
        if self._light is not None:
            image *= self._light * gain
        elif gain != 1.0:
            image *= gain
        out: np.ndarray = np.clip(image + 0.5, 0, 255).astype(np.uint8)
        return out

    def use_flicker(self, flicker: NoiseStream) -> None:
        """Draw each frame's exposure from `flicker` from now on (a reset's fresh stream)."""
        self._flicker = flicker

    def compress(self, frame: np.ndarray) -> np.ndarray:
        """The driver's work: the image mirrored left to right if it mirrors, then its JPEG,
        encoded and decoded (untouched without either)."""
        if self.profile.mirrored:
            frame = np.ascontiguousarray(frame[:, ::-1])
        if self.profile.jpeg_quality is None:
            return frame
        quality = [cv2.IMWRITE_JPEG_QUALITY, self.profile.jpeg_quality]
        ok, data = cv2.imencode(".jpg", frame, quality)
        if not ok:
            return frame
        decoded = cv2.imdecode(data, cv2.IMREAD_GRAYSCALE)
        return frame if decoded is None else np.asarray(decoded, np.uint8)
