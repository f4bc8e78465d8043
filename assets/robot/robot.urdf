<?xml version="1.0"?>
<!-- The miniature maze robot of the paper (section 3.2): 4.5 in diameter, 6 in tall, two
     continuous-rotation hobby servos (differential drive), casters front and rear, a white
     disc on top for the overhead camera, a front bumper for the touch sensor.
     Lengths in metres (1 in = 0.0254 m); the frame origin is under the centre, x forward,
     y to the left, z up. Dimensions match assets/robot/robot.yaml. -->
<robot name="maze_robot">
  <material name="body_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="disc_white"><color rgba="1 1 1 1"/></material>
  <material name="wheel_grey"><color rgba="0.25 0.25 0.25 1"/></material>

  <link name="base_link">
    <!-- chassis, Handy Board and servos: 0.55 kg, centre of mass low and 0.4 in behind the
         axle, so the robot always rests on its rear caster -->
    <inertial>
      <origin xyz="-0.01 0 0.04" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.0011" ixy="0" ixz="0" iyy="0.0011" iyz="0" izz="0.0009"/>
    </inertial>
    <!-- body: 4.5 in cylinder from 0.5 in to 5.875 in above the floor -->
    <visual>
      <origin xyz="0 0 0.080963" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05715" length="0.136525"/></geometry>
      <material name="body_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.080963" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05715" length="0.136525"/></geometry>
    </collision>
    <!-- the white disc on top: 4 in across, 6 in above the floor; a flat mesh so that the
         renderer shades it evenly (a cylinder's cap gets interpolated normals) -->
    <visual>
      <origin xyz="0 0 0.1524" rpy="0 0 0"/>
      <geometry><mesh filename="disc.obj"/></geometry>
      <material name="disc_white"/>
    </visual>
  </link>

  <!-- wheels: 2.5 in diameter, 1/4 in wide, 3.75 in apart (centre to centre) -->
  <link name="left_wheel">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="0.000005" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.03175" length="0.00635"/></geometry>
      <material name="wheel_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.03175" length="0.00635"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.047625 0.03175" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="0.000005" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.03175" length="0.00635"/></geometry>
      <material name="wheel_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.03175" length="0.00635"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.047625 0.03175" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <!-- rear caster: a 1/2 in ball, touching the floor -->
  <link name="rear_caster">
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="0.0000001" ixy="0" ixz="0" iyy="0.0000001" iyz="0" izz="0.0000001"/>
    </inertial>
    <!-- a 1 mm speck inside the ball: a link without a visual is drawn from its collision
         ball, which the body hides from any camera within 41 degrees of vertical; drawing
         it took 7% of each render of the robot -->
    <visual>
      <geometry><box size="0.001 0.001 0.001"/></geometry>
      <material name="body_black"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.00635"/></geometry>
    </collision>
  </link>
  <joint name="rear_caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rear_caster"/>
    <origin xyz="-0.04318 0 0.00635" rpy="0 0 0"/>
  </joint>

  <!-- front caster: a 1/2 in ball 1 mm above the floor, catching forward tilt -->
  <link name="front_caster">
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="0.0000001" ixy="0" ixz="0" iyy="0.0000001" iyz="0" izz="0.0000001"/>
    </inertial>
    <!-- a 1 mm speck inside the ball: a link without a visual is drawn from its collision
         ball, which the body hides from any camera within 41 degrees of vertical; drawing
         it took 7% of each render of the robot -->
    <visual>
      <geometry><box size="0.001 0.001 0.001"/></geometry>
      <material name="body_black"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.00635"/></geometry>
    </collision>
  </link>
  <joint name="front_caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_caster"/>
    <origin xyz="0.04318 0 0.00735" rpy="0 0 0"/>
  </joint>

  <!-- front bumper (touch sensor): 1.5 in wide, 1 in tall, its face 0.15 in proud of the body,
       narrow enough that its corners clear a neighbouring cube while the robot turns -->
  <link name="bumper">
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="0.0000001" ixy="0" ixz="0" iyy="0.0000001" iyz="0" izz="0.0000001"/>
    </inertial>
    <visual>
      <geometry><box size="0.00635 0.0381 0.0254"/></geometry>
      <material name="body_black"/>
    </visual>
    <collision>
      <geometry><box size="0.00635 0.0381 0.0254"/></geometry>
    </collision>
  </link>
  <joint name="bumper_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bumper"/>
    <origin xyz="0.057785 0 0.0254" rpy="0 0 0"/>
  </joint>
</robot>
