<?xml version="1.0"?>
<robot name="puck">
  <link name="table"/>
  <link name="puck">
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="0.0084" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0006"/>
    </inertial>
  </link>
  ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ<link name="arm">
    <inertial>
      <origin xyz="0.3 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0e-5" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="3e-4"/>
    </inertial>
  </link>
  <joint namtype="continuous">
    <parent link="puck"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.01"/>
  </joint>
<$robot>ç