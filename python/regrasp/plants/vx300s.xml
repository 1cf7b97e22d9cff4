<!--
  ViperX 300 6-DoF arm with a parallel-jaw gripper, written for regrasp.

  Figures (body frames, inertial frames, masses, inertias, joint axes and ranges,
  damping, armature, frictionloss, force ranges) are those of the Trossen Robotics
  ViperX 300 6DOF description as published in MuJoCo Menagerie (BSD-3-Clause). The
  collision shapes are primitives chosen here; there are no meshes. The six arm joints
  are driven by torque motors limited to the description's force ranges; the fingers by
  a stiff position servo (the description's 35 N force range) so the jaws close in a
  few tens of milliseconds.

  Contact settings are stated explicitly: elliptic cones with impratio 10 (as the
  description, for less slip in a grasp), condim 4 on the finger pads, solref/solimp
  below. Timestep 1 ms, the control period; implicitfast integration, and invdiscrete so
  that mj_inverse is consistent with the discrete-time integrator.
-->
<mujoco model="vx300s">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.001" integrator="implicitfast" cone="elliptic" impratio="10" gravity="0 0 -9.81">
    <flag invdiscrete="enable"/>
  </option>

  <default>
    <default class="vx300s">
      <joint axis="0 1 0"/>
      <geom type="capsule" condim="3" friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001"
            density="0" rgba="0.15 0.15 0.15 1"/>
      <motor ctrllimited="true" forcelimited="true"/>
      <default class="waist">
        <joint axis="0 0 1" range="-3.14158 3.14158" damping="2.86"/>
        <motor ctrlrange="-35 35" forcerange="-35 35"/>
      </default>
      <default class="shoulder">
        <joint range="-1.85005 1.25664" armature="0.004" frictionloss="0.06" damping="6.25"/>
        <motor ctrlrange="-57 57" forcerange="-57 57"/>
      </default>
      <default class="elbow">
        <joint range="-1.76278 1.6057" armature="0.072" frictionloss="1.74" damping="8.15"/>
        <motor ctrlrange="-25 25" forcerange="-25 25"/>
      </default>
      <default class="forearm_roll">
        <joint axis="1 0 0" range="-3.14158 3.14158" armature="0.060" damping="3.07"/>
        <motor ctrlrange="-10 10" forcerange="-10 10"/>
      </default>
      <default class="wrist_angle">
        <joint range="-1.8675 2.23402" damping="1.18"/>
        <motor ctrlrange="-35 35" forcerange="-35 35"/>
      </default>
      <default class="wrist_rotate">
        <joint axis="1 0 0" range="-3.14158 3.14158" damping="0.78"/>
        <motor ctrlrange="-35 35" forcerange="-35 35"/>
      </default>
      <default class="finger">
        <joint type="slide" armature="0.251" damping="10"/>
        <geom type="box" condim="4" solref="0.01 1" solimp="0.9 0.95 0.001" rgba="0.6 0.6 0.6 1"/>
        <default class="left_finger">
          <joint range="0.021 0.057"/>
        </default>
        <default class="right_finger">
          <joint range="-0.057 -0.021"/>
        </default>
      </default>
    </default>
  </default>

  <worldbody>
    <light pos="1 0 1.5" dir="-1 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.3 0.35 0.4 1" condim="3"/>
    <body name="base_link" childclass="vx300s">
      <inertial pos="-0.0534774 -0.000562575 0.0205961" quat="-0.00292324 0.712517 0.00480387 0.701633"
                mass="0.969034" diaginertia="0.0071633 0.00602451 0.00169819"/>
      <geom name="base" type="cylinder" size="0.055 0.0375" pos="0 0 0.0375"/>
      <body name="shoulder_link" pos="0 0 0.079">
        <inertial pos="0.000259233 -3.3552e-06 0.0116129" quat="-0.476119 0.476083 0.52279 0.522826"
                  mass="0.798614" diaginertia="0.00120156 0.00113744 0.0009388"/>
        <joint name="waist" class="waist"/>
        <geom name="shoulder" type="cylinder" size="0.045 0.025" pos="0 0 0.022"/>
        <body name="upper_arm_link" pos="0 0 0.04805">
          <inertial pos="0.0206949 4e-10 0.226459" quat="0 0.0728458 0 0.997343" mass="0.792592"
                    diaginertia="0.00911338 0.008925 0.000759317"/>
          <joint name="shoulder" class="shoulder"/>
          <geom name="upper_arm" fromto="0 0 0.03 0.05955 0 0.3" size="0.03"/>
          <body name="upper_forearm_link" pos="0.05955 0 0.3">
            <inertial pos="0.105723 0 0" quat="-0.000621631 0.704724 0.0105292 0.709403" mass="0.322228"
                      diaginertia="0.00144107 0.00134228 0.000152047"/>
            <joint name="elbow" class="elbow"/>
            <geom name="upper_forearm" fromto="0.03 0 0 0.2 0 0" size="0.028"/>
            <body name="lower_forearm_link" pos="0.2 0 0">
              <inertial pos="0.0513477 0.00680462 0" quat="-0.702604 -0.0796724 -0.702604 0.0796724"
                        mass="0.414823" diaginertia="0.0005911 0.000546493 0.000155707"/>
              <joint name="forearm_roll" class="forearm_roll"/>
              <geom name="lower_forearm" fromto="0.01 0 0 0.09 0 0" size="0.026"/>
              <body name="wrist_link" pos="0.1 0 0">
                <inertial pos="0.046743 -7.6652e-06 0.010565" quat="-0.00100191 0.544586 0.0026583 0.8387"
                          mass="0.115395" diaginertia="5.45707e-05 4.63101e-05 4.32692e-05"/>
                <joint name="wrist_angle" class="wrist_angle"/>
                <geom name="wrist" fromto="0.015 0 0 0.05 0 0" size="0.022"/>
                <body name="gripper_link" pos="0.069744 0 0">
                  <inertial pos="0.0395662 -2.56311e-07 0.00400649" quat="0.62033 0.619916 -0.339682 0.339869"
                            mass="0.251652" diaginertia="0.000689546 0.000650316 0.000468142"/>
                  <joint name="wrist_rotate" class="wrist_rotate"/>
                  <geom name="gripper_housing" type="box" size="0.03 0.06 0.02" pos="0.025 0 0.005"/>
                  <site name="pinch" pos="0.1 0 0" size="0.005" rgba="0.6 0.3 0.3 1" group="5"/>
                  <body name="gripper_prop_link" pos="0.0485 0 0">
                    <inertial pos="0.002378 2.85e-08 0" quat="0 0 0.897698 0.440611" mass="0.008009"
                              diaginertia="4.2979e-06 2.8868e-06 1.5314e-06"/>
                  </body>
                  <body name="left_finger_link" pos="0.0687 0 0">
                    <inertial pos="0.017344 -0.0060692 0" quat="0.449364 0.449364 -0.54596 -0.54596"
                              mass="0.034796" diaginertia="2.48003e-05 1.417e-05 1.20797e-05"/>
                    <joint name="left_finger" class="left_finger"/>
                    <geom name="left_finger_pad" class="finger" size="0.03 0.002 0.016" pos="0.035 -0.0105 0"/>
                  </body>
                  <body name="right_finger_link" pos="0.0687 0 0">
                    <inertial pos="0.017344 0.0060692 0" quat="0.44937 -0.44937 0.545955 -0.545955"
                              mass="0.034796" diaginertia="2.48002e-05 1.417e-05 1.20798e-05"/>
                    <joint name="right_finger" class="right_finger"/>
                    <geom name="right_finger_pad" class="finger" size="0.03 0.002 0.016" pos="0.035 0.0105 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint joint1="left_finger" joint2="right_finger" polycoef="0 -1 0 0 0"/>
  </equality>

  <contact>
    <exclude body1="base_link" body2="shoulder_link"/>
    <exclude body1="base_link" body2="upper_arm_link"/>
  </contact>

  <actuator>
    <motor class="waist" name="waist" joint="waist"/>
    <motor class="shoulder" name="shoulder" joint="shoulder"/>
    <motor class="elbow" name="elbow" joint="elbow"/>
    <motor class="forearm_roll" name="forearm_roll" joint="forearm_roll"/>
    <motor class="wrist_angle" name="wrist_angle" joint="wrist_angle"/>
    <motor class="wrist_rotate" name="wrist_rotate" joint="wrist_rotate"/>
    <position name="gripper" joint="left_finger" ctrlrange="0.021 0.057" kp="3000" kv="40"
              forcerange="-35 35" forcelimited="true"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 -0.96 1.16 0 -0.3 0 0.057 -0.057" ctrl="0 0 0 0 0 0 0.057"/>
  </keyframe>
</mujoco>
