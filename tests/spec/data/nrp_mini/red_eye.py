# Robot2Neuron: the NRP Braitenberg eye (tf_lib.detect_red) on the Husky's camera; the last
# share of red seen is kept in a variable.
import hbp_nrp_cle.tf_framework as nrp
from hbp_nrp_cle.robotsim.RobotInterface import Topic
import sensor_msgs.msg


@nrp.MapRobotSubscriber("camera", Topic('/husky/husky/camera', sensor_msgs.msg.Image))
@nrp.MapSpikeSource("red_left_eye", nrp.brain.sensors[slice(0, 3, 2)], nrp.poisson)
@nrp.MapSpikeSource("red_right_eye", nrp.brain.sensors[slice(1, 4, 2)], nrp.poisson)
@nrp.MapSpikeSource("green_blue_eye", nrp.brain.sensors[4], nrp.poisson)
@nrp.MapVariable("red_seen", initial_value=0.0)
@nrp.Robot2Neuron()
def red_eye(t, camera, red_left_eye, red_right_eye, green_blue_eye, red_seen):
    image_results = hbp_nrp_cle.tf_framework.tf_lib.detect_red(image=camera.value)
    red_left_eye.rate = 2000.0 * image_results.left
    red_right_eye.rate = 2000.0 * image_results.right
    green_blue_eye.rate = 75.0 * image_results.go_on
    red_seen.value = image_results.left + image_results.right
