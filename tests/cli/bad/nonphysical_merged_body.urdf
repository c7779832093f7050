<robot name='r'>
  <link name='base'/>
  <joint name='j' type='continuous'><parent link='base'/><child link='torso'/></joint>
  <link name='torso'><inertial><mass value='1'/><inertia ixx='0.1' iyy='0.1' izz='0.1' ixy='0' ixz='0' iyz='0'/></inertial></link>
  <joint name='plate_joint' type='fixed'><parent link='torso'/><child link='plate'/></joint>
  <link name='plate'><inertial><mass value='0.1'/><inertia ixx='-0.5' iyy='0.5' izz='0.5' ixy='0' ixz='0' iyz='0'/></inertial></link>
</robot>
