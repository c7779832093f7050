<robot name='r'>
  <link name='base'/>
  <joint name='j' type='continuous'><parent link='base'/><child link='arm'/><origin xyz='0 0 1'/></joint>
  <link name='arm'><inertial><origin xyz='0.5 0 0'/><mass value='1e308'/><inertia ixx='0.1' iyy='0.1' izz='0.1' ixy='0' ixz='0' iyz='0'/></inertial></link>
</robot>
