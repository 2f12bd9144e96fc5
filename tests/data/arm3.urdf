<?xml version="1.0"?>
<!-- A small test arm for the URDF loader (tests/cpp/test_urdf.cpp, tests/python/test_urdf.py).
     Chain base_link -> tool_link: revolute j1, revolute j2 (non-unit axis), a fixed joint on the
     chain, continuous j3, a fixed tool joint. Off the chain: a fixed sensor on link3 (lumped into
     link 3) and a prismatic finger (dropped). The base_link is not the root (world is). Every origin
     has a rotation, every <inertial> an offset and a rotation. -->
<robot name="arm3">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 0.3"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.2" rpy="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="40" velocity="2.0"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0.2 0.1 -0.3"/>
      <mass value="1.5"/>
      <inertia ixx="0.010" ixy="0.001" ixz="-0.0005" iyy="0.012" iyz="0.0008" izz="0.008"/>
    </inertial>
  </link>

  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.05 0.0 0.15" rpy="1.2 -0.4 0.25"/>
    <axis xyz="0 1 1"/>
    <limit lower="-2.0" upper="2.5" effort="30" velocity="1.5"/>
    <dynamics damping="0.3"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.15 -0.01 0.02" rpy="-0.1 0.3 0.2"/>
      <mass value="1.2"/>
      <inertia ixx="0.002" ixy="0.0002" ixz="0.0001" iyy="0.011" iyz="-0.0003" izz="0.0105"/>
    </inertial>
  </link>

  <joint name="link2_extension" type="fixed">
    <parent link="link2"/>
    <child link="link2b"/>
    <origin xyz="0.3 0 0" rpy="0 0.5 0"/>
  </joint>
  <link name="link2b">
    <inertial>
      <origin xyz="0.02 0.01 -0.03" rpy="0.4 0 0.1"/>
      <mass value="0.4"/>
      <inertia ixx="0.0006" ixy="0" ixz="0.00005" iyy="0.0005" iyz="0" izz="0.0007"/>
    </inertial>
  </link>

  <joint name="j3" type="continuous">
    <parent link="link2b"/>
    <child link="link3"/>
    <origin xyz="0.0 0.02 0.1" rpy="-0.3 0 0.7"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.0"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.05 0 0.01" rpy="0 0 0.5"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0.0001" ixz="0" iyy="0.0015" iyz="0.0001" izz="0.0012"/>
    </inertial>
  </link>

  <joint name="sensor_mount" type="fixed">
    <parent link="link3"/>
    <child link="sensor"/>
    <origin xyz="0.02 0.04 0.0" rpy="0.5 0.5 0"/>
  </joint>
  <link name="sensor">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00015"/>
    </inertial>
  </link>

  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool_link"/>
    <origin xyz="0.12 0 0.0" rpy="3.141592653589793 0.2 0"/>
  </joint>
  <link name="tool_link">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00001"/>
    </inertial>
  </link>

  <joint name="finger_joint" type="prismatic">
    <parent link="link3"/>
    <child link="finger"/>
    <origin xyz="0.1 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <link name="finger">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
    </inertial>
  </link>
</robot>
