<?xml version="1.0"?>
<!-- IFToMM benchmark A04, Bricard's mechanism (shared/references/README.md): five 1 m, 1 kg rods of
     0.1 m square section and six revolutes closing a loop with the ground link, which runs along z
     from (0, 0, 1) to the origin. The joints sit at the corners P0 = (0, 0, 0), P1 = (1, 0, 0),
     P2 = (1, -1, 0), P3 = (1, -1, 1), P4 = (0, -1, 1), P5 = (0, 0, 1), each axis normal to the two
     links that meet there: all links of length 1, twisted by 90 degrees, no offsets (the
     orthogonal Bricard linkage). Grübler counts 6 * 5 - 6 * 5 = 0 degrees of freedom; the geometry
     gives 1, so one of the 30 joint rows is redundant at every configuration: the solvers find it
     at set-up and name it once (`orthodyn info`). Gravity -y; no dissipation, so energy is
     conserved. Every rod's frame is the world's at t = 0 (q = 0 everywhere), its centre of mass at
     the rod's middle. -->
<scene name="bricard">
  <gravity xyz="0 -9.81 0"/>
  <body name="r1" mass="1"><inertia com="0.5 0 0" ixx="0.00166666666666667" iyy="0.0841666666666667" izz="0.0841666666666667"/></body>
  <body name="r2" mass="1"><inertia com="1 -0.5 0" ixx="0.0841666666666667" iyy="0.00166666666666667" izz="0.0841666666666667"/></body>
  <body name="r3" mass="1"><inertia com="1 -1 0.5" ixx="0.0841666666666667" iyy="0.0841666666666667" izz="0.00166666666666667"/></body>
  <body name="r4" mass="1"><inertia com="0.5 -1 1" ixx="0.00166666666666667" iyy="0.0841666666666667" izz="0.0841666666666667"/></body>
  <body name="r5" mass="1"><inertia com="0 -0.5 1" ixx="0.0841666666666667" iyy="0.00166666666666667" izz="0.0841666666666667"/></body>
  <joint name="j0" type="revolute" parent="world" child="r1" axis="0 1 0"/>
  <joint name="j1" type="revolute" parent="r1" child="r2" axis="0 0 1"><parent_frame xyz="1 0 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="j2" type="revolute" parent="r2" child="r3" axis="1 0 0"><parent_frame xyz="1 -1 0"/><child_frame xyz="1 -1 0"/></joint>
  <joint name="j3" type="revolute" parent="r3" child="r4" axis="0 1 0"><parent_frame xyz="1 -1 1"/><child_frame xyz="1 -1 1"/></joint>
  <joint name="j4" type="revolute" parent="r4" child="r5" axis="0 0 1"><parent_frame xyz="0 -1 1"/><child_frame xyz="0 -1 1"/></joint>
  <joint name="j5" type="revolute" parent="world" child="r5" axis="1 0 0"><parent_frame xyz="0 0 1"/><child_frame xyz="0 0 1"/></joint>
  <integrator name="rattle" h="1e-3"/>
  <duration value="10"/>
  <output joints="j0 j1 j2"/>
  <reference kind="self" times="1 2"
             source="Self-reference: this scene run by dopri5 at rtol 1e-12, atol 1e-14 (not an independent solution)"
             measure="The largest difference of any body coordinate (R entries, positions in m) from the self-reference at t = 1 and 2 s.">
    <self name="dopri5" h="1e-4" rtol="1e-12" atol="1e-14"/>
  </reference>
</scene>
