<?xml version="1.0"?>
<!-- An initial state off the constraint manifold (issue 12): the four-bar of IFToMM A02 with N = 1
     (two 1 m, 1 kg cranks and a coupler, all revolutes, gravity in -y), with the second crank's
     ground pivot 1 mm to the right of where the coupler's far end closes the loop. The tree joints
     place every rod from its coordinates, so the gap sits at the closing revolute 'close0' alone.
     The first step projects the state onto the constraints, the correction the least in the mass
     metric, and `orthodyn simulate` prints its size ("initial state projected onto the
     constraints"). The closing revolute also repeats 3 rows of the planar loop: they are found
     and named at set-up (`orthodyn info`). -->
<scene name="off-manifold-four-bar">
  <gravity xyz="0 -9.81 0"/>
  <body name="c0" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c1" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="k0" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <joint name="crank0" type="revolute" parent="world" child="c0" axis="0 0 1"/>
  <joint name="crank1" type="revolute" parent="world" child="c1" axis="0 0 1"><parent_frame xyz="1.001 0 0"/></joint>
  <joint name="coupler0" type="revolute" parent="c0" child="k0" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="close0" type="revolute" parent="c1" child="k0" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <state>
    <joint name="crank0" q="0" v="-1"/>
    <joint name="crank1" q="0" v="-1"/>
    <joint name="coupler0" q="0" v="1"/>
  </state>
  <integrator name="rattle" h="1e-3"/>
  <duration value="2"/>
  <reference kind="self" times="1 2"
             source="Self-reference: this scene run by dopri5 at rtol 1e-12, atol 1e-14 (not an independent solution)"
             measure="The largest difference of any body coordinate (R entries, positions in m) from the self-reference at t = 1 and 2 s.">
    <self name="dopri5" h="1e-4" rtol="1e-12" atol="1e-14"/>
  </reference>
</scene>
