<?xml version="1.0"?>
<!-- A 10-link chain: ten uniform 0.1 m, 0.1 kg rods hinged end to end about y, the first to the
     world, released at rest straight out along x under gravity (-z), 1 s. No closed form and no
     published solution: the reference is the same scene run by dopri5 at a much tighter tolerance
     (a self-reference, labelled so in the report). -->
<scene name="chain-10">
  <gravity xyz="0 0 -9.81"/>
  <body name="link0" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link1" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link2" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link3" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link4" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link5" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link6" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link7" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link8" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <body name="link9" mass="0.1"><inertia com="0.05 0 0" ixx="1.25e-6" iyy="8.33e-5" izz="8.33e-5"/></body>
  <joint name="j0" type="revolute" parent="world" child="link0" axis="0 1 0"/>
  <joint name="j1" type="revolute" parent="link0" child="link1" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j2" type="revolute" parent="link1" child="link2" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j3" type="revolute" parent="link2" child="link3" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j4" type="revolute" parent="link3" child="link4" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j5" type="revolute" parent="link4" child="link5" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j6" type="revolute" parent="link5" child="link6" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j7" type="revolute" parent="link6" child="link7" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j8" type="revolute" parent="link7" child="link8" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <joint name="j9" type="revolute" parent="link8" child="link9" axis="0 1 0">
    <parent_frame xyz="0.1 0 0"/>
  </joint>
  <integrator name="rattle" h="1e-3"/>
  <duration value="1"/>
  <output joints="j0 j1 j2 j3 j4 j5 j6 j7 j8 j9"/>
  <reference kind="self" times="0.5 1"
             source="Self-reference: this scene run by dopri5 at rtol 1e-12, atol 1e-14 (not an independent solution)"
             measure="The largest difference of any body coordinate (R entries, positions in m) from the self-reference at t = 0.5 and 1 s.">
    <self name="dopri5" h="1e-4" rtol="1e-12" atol="1e-14"/>
  </reference>
</scene>
