"""The overhead camera: 10 ft above the maze centre, 8-bit gray, rendered off-screen.

The static scene is rendered once, with its depth; each frame re-renders only the window
around the robot through an off-axis projection of the same camera, and — when the camera has
a robot layer (`twin.robot_layer`) — of the robot alone, kept where it is nearer than the
background (pixel for pixel what a full render gives, a test checks it). Lens noise comes last.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from mazelab.maze.model import INCH_M
from mazelab.vision.camera_profile import CameraProfile
from twin._pybullet import BulletClient, p
from twin.noise import NoiseStream
from twin.robot_layer import RobotLayer, nearer_of

CAMERA_HEIGHT_M = 120 * INCH_M  # paper 3.2: "mounted 10 feet above the center of the maze"
_NOISE_BANK = 8
_PAD_PX = 3
_LIGHT_DIRECTION = (0.0, 0.0, 1.0)  # lab lights overhead: flat, even shading, no highlights


def to_gray(rgba: np.ndarray) -> np.ndarray:
    """RGB(A) uint8 → 8-bit luma (ITU-R 601 weights, integer arithmetic)."""
    rgb = rgba[..., :3].astype(np.uint16)
    return ((77 * rgb[..., 0] + 150 * rgb[..., 1] + 29 * rgb[..., 2]) >> 8).astype(np.uint8)


def _pose(
    profile: CameraProfile, height_m: float, floor_side_m: float
) -> tuple[list[float], list[float], list[float], float, float]:
    """Eye, target, up, near and far [m] of a camera mounted as `profile` says: at its offset,
    10 ft up, its axis tilted from the vertical toward `tilt_toward_deg`, rolled about it."""
    if profile.ideal_pose:
        near, far = height_m - 0.5, height_m + 0.05
        return [0.0, 0.0, height_m], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], near, far
    eye = np.array([profile.offset_east_m, profile.offset_north_m, height_m])
    tilt, toward = math.radians(profile.tilt_deg), math.radians(profile.tilt_toward_deg)
    axis = np.array([math.sin(tilt) * math.sin(toward), math.sin(tilt) * math.cos(toward),
                     -math.cos(tilt)])  # fmt: skip
    north = np.array([0.0, 1.0, 0.0])
    up = north - axis * float(north @ axis)
    up /= np.linalg.norm(up)
    side = np.cross(axis, up)
    roll = math.radians(profile.roll_deg)
    up = up * math.cos(roll) + side * math.sin(roll)
    half = floor_side_m / 2
    corners = np.array([(x, y, z) for x in (-half, half) for y in (-half, half) for z in (0, 0.5)])
    depth = (corners - eye) @ axis
    near, far = max(0.05, float(depth.min()) - 0.1), float(depth.max()) + 0.1
    return list(eye), list(eye + axis), list(up), near, far


class OverheadCamera:
    """A fixed camera above the maze, as its profile mounts it (by default straight down
    from above the centre, north at the top of the image)."""

    def __init__(
        self,
        physics: BulletClient,
        floor_side_m: float,
        *,
        profile: CameraProfile | None = None,
        height_m: float = CAMERA_HEIGHT_M,
        noise: NoiseStream | None = None,
        noise_counts: float = 0.0,
        renderer: int = p.ER_TINY_RENDERER,
    ) -> None:
        profile = profile or CameraProfile()
        scale = profile.supersample
        width, height = profile.width_px * scale, profile.height_px * scale
        self.physics = physics
        self.profile = profile
        self.width, self.height = width, height  # the render's size (the frame's × supersample)
        self.out_width, self.out_height = profile.width_px, profile.height_px
        self.height_m = height_m
        self.renderer = renderer
        half = floor_side_m / 2 * (1 + profile.field_margin)
        aspect = width / height
        # the vertical field of view fits the floor top to bottom (or side to side if portrait)
        self.fov_deg = math.degrees(2 * math.atan(half / (height_m * min(1.0, aspect))))
        self.focal_px = height / 2 / math.tan(math.radians(self.fov_deg) / 2)
        eye, target, up, self.near_m, self.far_m = _pose(profile, height_m, floor_side_m)
        self.eye_m = tuple(eye)
        self.view = p.computeViewMatrix(eye, target, up)
        self.projection = p.computeProjectionMatrixFOV(
            self.fov_deg, aspect, self.near_m, self.far_m
        )
        self._view_np = np.array(self.view).reshape(4, 4).T
        self._proj_np = np.array(self.projection).reshape(4, 4).T
        self._background: np.ndarray | None = None
        self._background_depth: np.ndarray | None = None
        self.robot_layer: RobotLayer | None = None
        self._noise_bank: tuple[np.ndarray, np.ndarray] | None = None  # (brighter, darker)
        self._noise = noise
        if noise is not None and noise_counts > 0:
            shape = (_NOISE_BANK, self.out_height + 16, self.out_width + 16)
            bank = np.round(noise.rng.normal(0.0, noise_counts, shape))
            # as two saturating 8-bit parts: adding one and subtracting the other clips as
            # the sum would (a pixel's noise is one or the other), in two fast passes
            self._noise_bank = (
                np.clip(bank, 0, 255).astype(np.uint8),
                np.clip(-bank, 0, 255).astype(np.uint8),
            )
        self.renders = 0

    # -- geometry ----------------------------------------------------------------------
    def project(self, points_m: np.ndarray) -> np.ndarray:
        """World points (N, 3) [m] → image coordinates (N, 2) as OpenCV counts them: u right,
        v down, pixel centres at integers.

        Measured on TinyRenderer (`tests/twin/test_camera.py`): the pixel in column j is lit by
        what projects to u = j, the pixel in row i by what projects one row lower than the
        plain NDC mapping gives, hence the −1 on v.
        """
        pts = np.atleast_2d(np.asarray(points_m, dtype=np.float64))
        homo = np.hstack([pts, np.ones((pts.shape[0], 1))])
        clip = (self._proj_np @ self._view_np @ homo.T).T
        ndc = clip[:, :3] / clip[:, 3:4]
        u = (ndc[:, 0] + 1) / 2 * self.width
        v = (1 - ndc[:, 1]) / 2 * self.height - 1.0
        return np.stack([u, v], axis=1)

    def project_to_frame(self, points_m: np.ndarray) -> np.ndarray:
        """`project`, in the delivered frame's pixels (a supersampled render is averaged
        down, a mirroring driver flips it) and before any lens distortion."""
        scale = self.profile.supersample
        out: np.ndarray = (self.project(points_m) + 0.5) / scale - 0.5
        if self.profile.mirrored:
            out[:, 0] = self.out_width - 1 - out[:, 0]
        return out

    def _window_projection(self, x0: int, x1: int, y0: int, y1: int) -> tuple[float, ...]:
        xl, xr = 2 * x0 / self.width - 1, 2 * x1 / self.width - 1
        yb, yt = 1 - 2 * y1 / self.height, 1 - 2 * y0 / self.height
        cx, sx = (xl + xr) / 2, (xr - xl) / 2
        cy, sy = (yb + yt) / 2, (yt - yb) / 2
        m = self._proj_np.copy()
        m[0] = (self._proj_np[0] - cx * self._proj_np[3]) / sx
        m[1] = (self._proj_np[1] - cy * self._proj_np[3]) / sy
        return tuple(float(v) for v in m.T.ravel())

    # -- rendering ---------------------------------------------------------------------
    def _render(self, width: int, height: int, projection: tuple[float, ...]) -> np.ndarray:
        return self._render_with_depth(width, height, projection, self.physics)[0]

    def _render_with_depth(
        self, width: int, height: int, projection: tuple[float, ...], physics: BulletClient
    ) -> tuple[np.ndarray, np.ndarray]:
        """Gray image and depth buffer of one physics server's scene."""
        self.renders += 1
        _, _, rgba, depth, _ = physics.getCameraImage(
            width,
            height,
            self.view,
            projection,
            shadow=0,
            lightDirection=_LIGHT_DIRECTION,
            lightAmbientCoeff=0.6,
            lightDiffuseCoeff=0.4,
            lightSpecularCoeff=0.0,
            renderer=self.renderer,
            flags=p.ER_NO_SEGMENTATION_MASK,
        )
        gray = to_gray(np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4)))
        return gray, np.reshape(np.asarray(depth, dtype=np.float32), (height, width))

    def render_full(self) -> np.ndarray:
        """A whole-frame render of the scene as it is now, without noise."""
        return self._render(self.width, self.height, self.projection)

    def capture_background(self) -> None:
        """Render the static scene once, with its depth (call before the robot is added)."""
        self._background, self._background_depth = self._render_with_depth(
            self.width, self.height, self.projection, self.physics
        )

    def edge_gray(self) -> float:
        """The background's median gray along the frame's edge (what lies beyond it)."""
        if self._background is None:
            raise RuntimeError("capture_background() must run first")
        edge = np.concatenate([self._background[0], self._background[-1]])
        return float(np.median(edge))

    def attach_robot_layer(self, layer: RobotLayer) -> None:
        """Render the robot from `layer` over the background (the scene's client must then
        hold nothing else that moves)."""
        self.robot_layer = layer

    def robot_window(
        self, x_m: float, y_m: float, radius_m: float, height_m: float
    ) -> tuple[int, int, int, int]:
        """The pixel box (x0, x1, y0, y1) that contains a robot-sized cylinder at (x, y)."""
        corners = np.array(
            [
                (x_m + dx, y_m + dy, z)
                for dx in (-radius_m, radius_m)
                for dy in (-radius_m, radius_m)
                for z in (0.0, height_m)
            ]
        )
        uv = self.project(corners)
        x0 = max(0, math.floor(uv[:, 0].min()) - _PAD_PX)
        x1 = min(self.width, math.ceil(uv[:, 0].max()) + 1 + _PAD_PX)
        y0 = max(0, math.floor(uv[:, 1].min()) - _PAD_PX)
        y1 = min(self.height, math.ceil(uv[:, 1].max()) + 1 + _PAD_PX)
        # TinyRenderer shades odd-width images differently from the full frame: keep it even.
        if (x1 - x0) % 2:
            x1, x0 = (x1 + 1, x0) if x1 < self.width else (x1, x0 - 1)
        if (y1 - y0) % 2:
            y1, y0 = (y1 + 1, y0) if y1 < self.height else (y1, y0 - 1)
        return x0, x1, y0, y1

    def clean_frame(self, robot_window: tuple[int, int, int, int] | None) -> np.ndarray:
        """The background with the window around the robot re-rendered, without noise."""
        if self._background is None:
            raise RuntimeError("capture_background() must run before frames are taken")
        frame = self._background.copy()
        if robot_window is not None:
            x0, x1, y0, y1 = robot_window
            if x1 > x0 and y1 > y0:
                frame[y0:y1, x0:x1] = self._render_window(x0, x1, y0, y1)
        return frame

    def _render_window(self, x0: int, x1: int, y0: int, y1: int) -> np.ndarray:
        projection = self._window_projection(x0, x1, y0, y1)
        layer = self.robot_layer
        if layer is None:
            return self._render(x1 - x0, y1 - y0, projection)
        assert self._background is not None
        assert self._background_depth is not None
        layer.sync()
        gray, depth = self._render_with_depth(x1 - x0, y1 - y0, projection, layer.physics)
        return nearer_of(
            gray, depth, self._background[y0:y1, x0:x1], self._background_depth[y0:y1, x0:x1]
        )

    def use_noise(self, noise: NoiseStream) -> None:
        """Pick each frame's noise with `noise` from now on (a reset's fresh stream; the bank
        of noise frames stays)."""
        self._noise = noise

    def add_noise(self, frame: np.ndarray) -> np.ndarray:
        """Lens and sensor noise: one of a seeded bank of Gaussian frames, shifted at random."""
        if self._noise_bank is None or self._noise is None:
            return frame
        k = int(self._noise.uniform() * _NOISE_BANK)
        dy = int(self._noise.uniform() * 16)
        dx = int(self._noise.uniform() * 16)
        brighter, darker = (
            part[k, dy : dy + self.out_height, dx : dx + self.out_width]
            for part in self._noise_bank
        )
        noisy: np.ndarray = cv2.subtract(cv2.add(frame, brighter), darker)
        return noisy
