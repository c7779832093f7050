<?xml version="1.0"?>
<!-- A pendulum: a 1 kg rod of length 1 m (its centre of mass 0.5 m below the hinge), hinged to
     the world about y, released from 0.5 rad with a light damper. orthodyn simulate pendulum.xml -->
<scene name="pendulum">
  <gravity xyz="0 0 -9.81"/>
  <body name="rod" mass="1">
    <inertia com="0 0 -0.5" ixx="0.0834" iyy="0.0834" izz="0.0001"/>
  </body>
  <joint name="hinge" type="revolute" parent="world" child="rod" axis="0 1 0">
    <parent_frame xyz="0 0 1"/>
  </joint>
  <joint_spring_damper name="hinge.damping" joint="hinge" damping="0.01"/>
  <state>
    <joint name="hinge" q="0.5" v="0"/>
  </state>
  <integrator name="rattle" h="1e-3"/>
  <duration value="2"/>
  <output bodies="rod" joints="hinge" multipliers="hinge"/>
  <!-- The damper makes the pendulum have no closed form: a self-reference. -->
  <reference kind="self" times="1 2"
             source="Self-reference: this scene run by dopri5 at rtol 1e-12, atol 1e-14 (not an independent solution)"
             measure="The largest difference of any body coordinate (R entries, positions in m) from the self-reference at t = 1 and 2 s.">
    <self name="dopri5" rtol="1e-12" atol="1e-14" h="1e-3"/>
  </reference>
</scene>
