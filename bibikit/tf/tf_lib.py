"""``hbp_nrp_cle.tf_framework.tf_lib``: the NRP's image helpers for transfer functions.

Written for bibikit after the NRP's semantics (CLE 2.3.2, ``tf_framework/tf_lib.py``), with
OpenCV doing the colour conversions so the results are the pixels the NRP counted:

* :func:`detect_red` — the Braitenberg experiments' eye: the share of red pixels (OpenCV HSV
  hue exactly 0, saturation and value ≥ 30) in the left and right image halves, each doubled
  (a half image's share of the whole), and ``go_on``, the share of non-red pixels. No image
  yet: all three are 0.
* :func:`get_color_values` — the image resized to ``width`` × ``height`` (OpenCV bilinear),
  each channel ``c`` in [0, 1) (``value / 256``) intensified to ``5000**c / 5000``, split into
  left and right halves (flattened row by row).
* :func:`find_centroid_hsv` — the mean pixel (column, row) of the pixels inside an HSV range
  (truncated to whole pixels), or None.
* ``cam`` (a :class:`Camera`) — pinhole conversions between pixels, image-centred metric
  coordinates, normalised coordinates and (azimuth, elevation) angles in degrees, for an
  image calibrated at 320 × 240 pixels with a focal length of 160 pixels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bibikit.sandbox import Facade
from bibikit.tf.cv_bridge import CvBridge, opencv

bridge = CvBridge()
_RED_LOW = np.array([0, 30, 30])
_RED_HIGH = np.array([0, 255, 255])


@dataclass
class RedDetection:
    """What :func:`detect_red` found (shares of the image, 0–1; ``left``/``right`` up to 1)."""

    left: float
    right: float
    go_on: float


def _hsv(image: Any) -> tuple[np.ndarray, np.ndarray]:
    """The rgb8 pixels of an image message and their OpenCV HSV values."""
    cv2 = opencv()
    pixels = bridge.imgmsg_to_cv2(image, "rgb8")
    return pixels, cv2.cvtColor(pixels, cv2.COLOR_RGB2HSV)


def detect_red(image: Any) -> RedDetection:
    """The Braitenberg demo's red detector (module docstring); ``image`` may be None."""
    if image is None:
        return RedDetection(0.0, 0.0, 0.0)
    pixels, hsv = _hsv(image)
    size = pixels.shape[0] * pixels.shape[1]
    if size == 0:
        return RedDetection(0.0, 0.0, 0.0)
    red = opencv().inRange(hsv, _RED_LOW, _RED_HIGH) > 0
    half = pixels.shape[1] // 2
    left, right = int(red[:, :half].sum()), int(red[:, half:].sum())
    return RedDetection(2 * left / size, 2 * right / size, (size - left - right) / size)


@dataclass
class ColorValues:
    """:func:`get_color_values`' channels of the left and right image halves."""

    left_red: np.ndarray
    left_green: np.ndarray
    left_blue: np.ndarray
    right_red: np.ndarray
    right_green: np.ndarray
    right_blue: np.ndarray


def get_color_values(image: Any, width: int = 40, height: int = 30) -> ColorValues:
    """The intensified colour channels of the resized image, by half (module docstring);
    zeros (``width // 2 · height`` each) when there is no image yet."""
    half = width // 2
    if image is None:
        zeros = [np.zeros(half * height) for _ in range(6)]
        return ColorValues(*zeros)
    scaled = bridge.imgmsg_to_cv2(image, "rgb8") / 256.0
    scaled = opencv().resize(scaled, (width, height))
    scaled = 5000.0**scaled / 5000.0
    channels = [scaled[:, columns, c].flatten()
                for columns in (slice(0, half), slice(half, width)) for c in range(3)]
    return ColorValues(*channels)


def find_centroid_hsv(image: Any, lower: Any, upper: Any) -> tuple[int, int] | None:
    """The (column, row) centroid of the pixels whose HSV lies in [lower, upper] and that
    are not black, truncated to whole pixels; None without such pixels or an image."""
    if image is None:
        return None
    cv2 = opencv()
    pixels, hsv = _hsv(image)
    inside = cv2.inRange(hsv, np.array(lower, dtype=np.uint8),
                         np.array(upper, dtype=np.uint8)) > 0
    lit = cv2.cvtColor(pixels, cv2.COLOR_RGB2GRAY) > 0
    rows, columns = np.nonzero(inside & lit)
    if rows.size == 0:
        return None
    return int(columns.mean()), int(rows.mean())


class Camera:
    """Pinhole conversions for the NRP's calibrated camera (320 × 240 pixels, focal length
    160 pixels, centre (160, 120)), scaled to the image size set with
    :meth:`set_image_size`. Metric coordinates are offsets from the image centre divided by
    the focal length; normalised ones are in [−1, 1]; angles are degrees, azimuth positive
    to the left and elevation positive upwards."""

    cal_width, cal_height = 320, 240
    cal_fx = cal_fy = 160.0
    cal_cx, cal_cy = 160.0, 120.0

    def __init__(self) -> None:
        self.set_image_size(self.cal_width, self.cal_height)

    def set_image_size(self, w: int, h: int) -> bool:
        """Scale the calibration to a ``w`` × ``h`` image; False (unchanged) unless both > 0."""
        if w <= 0 or h <= 0:
            return False
        self.width, self.height = w, h
        sx, sy = w / self.cal_width, h / self.cal_height
        self.fx, self.cx = self.cal_fx * sx, self.cal_cx * sx
        self.fy, self.cy = self.cal_fy * sy, self.cal_cy * sy
        return True

    def pixel2metric(self, u: float, v: float) -> tuple[float, float]:
        return (u - self.cx) / self.fx, (v - self.cy) / self.fy

    def metric2pixel(self, xm: float, ym: float) -> tuple[float, float]:
        return xm * self.fx + self.cx, ym * self.fy + self.cy

    @staticmethod
    def metric2angle(xm: float, ym: float) -> tuple[float, float]:
        azimuth = -math.degrees(math.atan(xm))
        elevation = -math.degrees(math.asin(ym / math.sqrt(xm**2 + ym**2 + 1.0)))
        return azimuth, elevation

    @staticmethod
    def angle2metric(a: float, e: float) -> tuple[float, float]:
        xm = -math.tan(math.radians(a))
        return xm, -math.tan(math.radians(e)) * math.sqrt(xm**2 + 1.0)

    def pixel2angle(self, u: float, v: float) -> tuple[float, float]:
        return self.metric2angle(*self.pixel2metric(u, v))

    def angle2pixel(self, a: float, e: float) -> tuple[float, float]:
        return self.metric2pixel(*self.angle2metric(a, e))

    def pixel2norm(self, u: float, v: float) -> tuple[float, float]:
        return 2.0 * u / self.width - 1.0, 2.0 * v / self.height - 1.0

    def norm2pixel(self, x: float, y: float) -> tuple[float, float]:
        return self.width * (x + 1.0) / 2.0, self.height * (y + 1.0) / 2.0

    def norm2angle(self, x: float, y: float) -> tuple[float, float]:
        return self.pixel2angle(*self.norm2pixel(x, y))

    def norm2metric(self, x: float, y: float) -> tuple[float, float]:
        return self.pixel2metric(*self.norm2pixel(x, y))



def tf_lib_module() -> Facade:
    """A fresh ``hbp_nrp_cle.tf_framework.tf_lib`` for one experiment (its own :data:`cam`,
    so one experiment's ``cam.set_image_size`` never reaches another's), holding only its
    helpers (a module the restricted policy hands out)."""
    names = {name: globals()[name] for name in ("detect_red", "get_color_values",
                                                "find_centroid_hsv", "Camera", "bridge",
                                                "RedDetection", "ColorValues")}
    module = Facade("hbp_nrp_cle.tf_framework.tf_lib", {**names, "cam": Camera()},
                    restricted=False)
    module.__doc__ = __doc__
    return module
