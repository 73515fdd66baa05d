# Neuron2Robot: the actor neurons' membrane potentials steer the Husky (the NRP's linear_twist).
import hbp_nrp_cle.tf_framework as nrp
from hbp_nrp_cle.robotsim.RobotInterface import Topic
import geometry_msgs.msg


@nrp.MapSpikeSink("left_wheel_neuron", nrp.brain.actors[1], nrp.leaky_integrator_alpha)
@nrp.MapSpikeSink("right_wheel_neuron", nrp.brain.actors[2], nrp.leaky_integrator_alpha)
@nrp.Neuron2Robot(Topic('/husky/husky/cmd_vel', geometry_msgs.msg.Twist))
def wheels(t, left_wheel_neuron, right_wheel_neuron):
    left, right = left_wheel_neuron.voltage, right_wheel_neuron.voltage
    return geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=20.0 * min(left, right)),
                                   angular=geometry_msgs.msg.Vector3(z=100.0 * (right - left)))
