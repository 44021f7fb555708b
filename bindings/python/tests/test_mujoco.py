"""lingo inside MuJoCo's own Python bindings: a two-link arm written here,
brought to a target by a lingo controller called at every mj_step."""

import math

import mujoco
import numpy as np

import lingo

ARM = """
<mujoco model="two-link arm">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="upper" pos="0 0 0">
      <joint name="shoulder" type="hinge" axis="0 1 0" damping="0.05"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.5"/>
      <body name="fore" pos="0.3 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0" damping="0.05"/>
        <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.02" mass="0.3"/>
        <site name="tip" pos="0.25 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="shoulder" ctrlrange="-8 8" ctrllimited="true"/>
    <motor joint="elbow" ctrlrange="-8 8" ctrllimited="true"/>
  </actuator>
</mujoco>
"""

SCHEMA = """
name = "two-link-arm"
description = "A two-link planar arm in a vertical plane, shoulder at the origin. Bring the joints to the target angles and hold them. Success: both joints within 0.05 rad of their targets after 3 s."
kind = "controller"
entry = "controller"
output = "vec2"
output_doc = "torques on the shoulder and elbow in N m; the motors saturate at 8"
max_operations = 10000

[[inputs]]
name = "joint_angles"
type = "vec2"
doc = "shoulder and elbow angles in radians"

[[inputs]]
name = "joint_velocities"
type = "vec2"
doc = "shoulder and elbow angular velocities in rad/s"

[[inputs]]
name = "target_angles"
type = "vec2"
doc = "the angles to reach, in radians"

[[inputs]]
name = "gravity_torque"
type = "vec2"
doc = "the torques that hold the arm still against gravity where it is, in N m"
"""

# A PD law with gravity compensation, as a person would write it.
CONTROLLER = """
fn controller(joint_angles, joint_velocities, target_angles, gravity_torque) {
    let error = target_angles - joint_angles;
    clip(gravity_torque + 40.0 * error - 4.0 * joint_velocities, -8.0, 8.0)
}
"""


def test_a_lingo_controller_brings_a_mujoco_arm_to_its_target():
    model = mujoco.MjModel.from_xml_string(ARM)
    data = mujoco.MjData(model)
    controller = lingo.Controller(CONTROLLER, lingo.Schema.from_toml(SCHEMA))
    target = np.array([-math.pi / 3, math.pi / 2])
    for _ in range(int(3.0 / model.opt.timestep)):
        # The gravity torque is what MuJoCo's bias force holds with zero velocity.
        saved = data.qvel.copy()
        data.qvel[:] = 0
        mujoco.mj_forward(model, data)
        gravity = data.qfrc_bias.copy()
        data.qvel[:] = saved
        data.ctrl[:] = controller(joint_angles=data.qpos, joint_velocities=data.qvel,
                                  target_angles=target, gravity_torque=gravity)
        mujoco.mj_step(model, data)
    error = np.abs(data.qpos - target)
    print(f"after {data.time:.1f} s the joint errors are {error} rad")
    assert error.max() < 0.05
    assert np.abs(data.qvel).max() < 0.1
