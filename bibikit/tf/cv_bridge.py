"""``cv_bridge`` without ROS: camera messages to numpy arrays (OpenCV images) and back.

NRP transfer functions call ``CvBridge().imgmsg_to_cv2(camera.value, "rgb8")`` and hand the
array to ``cv2``; :class:`CvBridge` does the same on bibikit's ``sensor_msgs.Image``. OpenCV
itself (``cv2``, from ``pip install 'bibikit[nrp]'``) is imported only when a conversion
needs it (to grey) or a transfer function uses it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bibikit.msgs.sensor import Image
from bibikit.msgs.std import Header
from bibikit.sandbox.facades import opencv

_CHANNELS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1, "8UC1": 1, "8UC3": 3,
             "8UC4": 4}


class CvBridgeError(TypeError):
    """An image conversion cv_bridge does not do (its own error type)."""


def _pixels(message: Any) -> np.ndarray:
    encoding = getattr(message, "encoding", None)
    if encoding not in _CHANNELS:
        raise CvBridgeError(f"cannot convert an image of encoding {encoding!r}; bibikit's "
                            f"cv_bridge converts {', '.join(_CHANNELS)}")
    channels = _CHANNELS[encoding]
    rows = np.frombuffer(bytes(message.data), dtype=np.uint8).reshape(message.height,
                                                                    message.step)
    image = rows[:, : message.width * channels].reshape(message.height, message.width, channels)
    return image[:, :, 0] if channels == 1 else image


class CvBridge:
    """Converts between ``sensor_msgs.Image`` messages and numpy (OpenCV) images."""

    def imgmsg_to_cv2(self, img_msg: Any, desired_encoding: str = "passthrough") -> np.ndarray:
        """The image as a writable ``uint8`` array (rows × columns × channels, or rows ×
        columns for one channel) in ``desired_encoding``: ``passthrough`` keeps the
        message's, ``rgb8`` and ``bgr8`` swap channels, ``mono8`` is grey."""
        image = _pixels(img_msg)
        source = img_msg.encoding
        if desired_encoding in ("passthrough", source):
            return image.copy()
        if {source, desired_encoding} == {"rgb8", "bgr8"}:
            return np.ascontiguousarray(image[:, :, ::-1])
        if desired_encoding == "mono8" and source in ("rgb8", "bgr8"):
            cv2 = opencv()
            return cv2.cvtColor(image, cv2.COLOR_RGB2GRAY if source == "rgb8"
                                else cv2.COLOR_BGR2GRAY)
        raise CvBridgeError(f"cannot convert {source} to {desired_encoding}")

    def cv2_to_imgmsg(self, cvim: np.ndarray, encoding: str = "passthrough") -> Image:
        """A ``sensor_msgs.Image`` of a ``uint8`` array (``passthrough``: 8UC1/8UC3/8UC4)."""
        array = np.ascontiguousarray(cvim)
        if array.dtype != np.uint8 or array.ndim not in (2, 3):
            raise CvBridgeError(f"bibikit's cv_bridge converts uint8 images, not "
                                f"{array.dtype} of shape {array.shape}")
        channels = 1 if array.ndim == 2 else array.shape[2]
        if encoding == "passthrough":
            encoding = f"8UC{channels}"
        if _CHANNELS.get(encoding) != channels:
            raise CvBridgeError(f"an image of {channels} channel(s) cannot be {encoding}")
        height, width = array.shape[:2]
        return Image(header=Header(), height=height, width=width, encoding=encoding,
                     is_bigendian=0, step=width * channels, data=array.tobytes())
