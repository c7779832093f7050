<robot name='antenna'>
  <link name='base'/>
  <joint name='waist' type='continuous'><parent link='base'/><child link='torso'/><axis xyz='0 0 1'/></joint>
  <link name='torso'><inertial><mass value='5'/><inertia ixx='0.1' iyy='0.1' izz='0.05' ixy='0' ixz='0' iyz='0'/></inertial></link>
  <joint name='antenna_joint' type='fixed'><parent link='torso'/><child link='antenna'/><origin xyz='0 0 0.2'/></joint>
  <link name='antenna'><inertial><mass value='0.01'/><inertia ixx='-3.5e-8' iyy='3.5e-8' izz='9.1e-8' ixy='0' ixz='0' iyz='0'/></inertial></link>
</robot>
