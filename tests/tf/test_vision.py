"""What NRP camera transfer functions use: cv_bridge, the NRP's tf_lib helpers and the NRP
package names, on images whose red pixels are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bibikit.msgs.sensor import Image
from bibikit.tf import tf_lib
from bibikit.tf.cv_bridge import CvBridge, CvBridgeError
from bibikit.tf.namespace import build_globals
from bibikit.tf.api import ClientLogger, NrpApi

BRIDGE = CvBridge()


def _image(pixels: np.ndarray) -> Image:
    return BRIDGE.cv2_to_imgmsg(np.asarray(pixels, dtype=np.uint8), "rgb8")


def _filled(height: int, width: int, colour: tuple[int, int, int]) -> np.ndarray:
    return np.tile(np.array(colour, dtype=np.uint8), (height, width, 1))


def test_cv_bridge_round_trip_and_channel_order() -> None:
    pixels = np.arange(4 * 6 * 3, dtype=np.uint8).reshape(4, 6, 3)
    message = _image(pixels)
    assert (message.width, message.height, message.step, message.encoding) == (6, 4, 18, "rgb8")
    back = BRIDGE.imgmsg_to_cv2(message, "rgb8")
    assert np.array_equal(back, pixels) and back.flags.writeable
    assert np.array_equal(BRIDGE.imgmsg_to_cv2(message, "bgr8"), pixels[:, :, ::-1])
    assert BRIDGE.imgmsg_to_cv2(message, "mono8").shape == (4, 6)
    with pytest.raises(CvBridgeError, match="cannot convert rgb8 to 16UC1"):
        BRIDGE.imgmsg_to_cv2(message, "16UC1")


# Which colours OpenCV's HSV calls red in the Braitenberg detector: hue exactly 0 (for V = R,
# H = 30·(G − B)/(V − min), rounded), saturation 255·(V − min)/V ≥ 30, value V ≥ 30.
@pytest.mark.parametrize("colour, red", [
    ((255, 0, 0), True), ((153, 0, 0), True), ((255, 200, 200), True),
    ((255, 230, 230), False),  # saturation 25
    ((200, 10, 0), False),  # hue 30·10/200 = 1.5 → 2
    ((20, 0, 0), False),  # value 20
    ((0, 0, 255), False),
])
def test_detect_red_counts_what_opencv_calls_red(colour, red) -> None:
    found = tf_lib.detect_red(_image(_filled(6, 8, colour)))
    expected = (1.0, 1.0, 0.0) if red else (0.0, 0.0, 1.0)
    assert (found.left, found.right, found.go_on) == expected


def test_detect_red_splits_the_image_in_halves() -> None:
    pixels = _filled(10, 20, (0, 0, 255))
    pixels[:, :5] = (255, 0, 0)  # a quarter of the image, all in the left half
    pixels[:2, 15:] = (255, 0, 0)  # 10 pixels in the right half
    found = tf_lib.detect_red(_image(pixels))
    assert math.isclose(found.left, 2 * 50 / 200)
    assert math.isclose(found.right, 2 * 10 / 200)
    assert math.isclose(found.go_on, 140 / 200)
    none = tf_lib.detect_red(None)
    assert (none.left, none.right, none.go_on) == (0.0, 0.0, 0.0)


def test_get_color_values_intensifies_each_half() -> None:
    pixels = _filled(30, 40, (128, 0, 255))
    values = tf_lib.get_color_values(_image(pixels))
    assert values.left_red.shape == (20 * 30,)
    assert np.allclose(values.left_red, 5000 ** (128 / 256) / 5000)
    assert np.allclose(values.right_blue, 5000 ** (255 / 256) / 5000)
    assert np.allclose(values.left_green, 1 / 5000)
    empty = tf_lib.get_color_values(None, width=10, height=4)
    assert empty.right_green.shape == (20,) and not empty.right_green.any()


def test_find_centroid_hsv_finds_a_green_square() -> None:
    pixels = np.zeros((48, 64, 3), dtype=np.uint8)
    pixels[10:20, 30:50] = (23, 230, 23)
    assert tf_lib.find_centroid_hsv(_image(pixels), [50, 100, 100], [70, 255, 255]) == (39, 14)
    assert tf_lib.find_centroid_hsv(_image(pixels), [0, 100, 100], [10, 255, 255]) is None


def test_the_camera_helper_converts_pixels_and_angles() -> None:
    cam = tf_lib.Camera()
    assert cam.pixel2angle(160, 120) == (0.0, 0.0)
    assert math.isclose(cam.pixel2angle(0, 120)[0], 45.0)  # 160 px left of centre at f = 160
    assert cam.set_image_size(640, 480) and (cam.fx, cam.cx) == (320.0, 320.0)
    assert not cam.set_image_size(-1, 480) and cam.width == 640
    u, v = cam.angle2pixel(*cam.pixel2angle(100, 50))
    assert math.isclose(u, 100) and math.isclose(v, 50)
    assert cam.pixel2norm(0, 480) == (-1.0, 1.0)


def test_transfer_functions_import_the_nrp_names() -> None:
    nrp = NrpApi()
    namespace = build_globals(nrp, 0, "eye", "eye.py", ClientLogger([]))
    code = (
        "from cv_bridge import CvBridge as Bridge\n"
        "from hbp_nrp_cle.robotsim.RobotInterface import Topic as T\n"
        "import hbp_nrp_cle.tf_framework.tf_lib\n"
        "from hbp_nrp_cle.tf_framework import tf_lib\n"
        "import gazebo_msgs.msg\n"
        "import cv2 as opencv\n"
        "lib = hbp_nrp_cle.tf_framework.tf_lib\n"
        "grey = cv2.cvtColor(CvBridge().imgmsg_to_cv2(image), cv2.COLOR_RGB2GRAY)\n"
    )
    namespace["image"] = _image(_filled(2, 2, (255, 0, 0)))
    exec(compile(code, "eye.py", "exec"), namespace)
    assert namespace["Bridge"] is CvBridge and namespace["T"] is nrp.Topic
    assert namespace["lib"] is namespace["tf_lib"] is nrp.tf_lib
    assert namespace["gazebo_msgs"].msg.ModelStates().name == []
    assert namespace["opencv"].__name__ == "cv2" and namespace["grey"].shape == (2, 2)
    assert NrpApi().tf_lib.cam is not nrp.tf_lib.cam  # one experiment's cam is its own
