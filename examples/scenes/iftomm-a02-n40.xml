<?xml version="1.0"?>
<!-- IFToMM benchmark A02, the N four-bar mechanism with N = 40: 2N + 1 = 81 uniform 1 m, 1 kg rods
     (the 41 cranks c0..c40 hinged to the ground at x = 0, 1, ..., 40 and the 40 couplers k0..k39
     joining their tops), gravity 9.81 in -y, 20 s. At t = 0 the cranks are vertical and the top
     of the first crank, B0, moves at 1 m/s along x (every crank turns at -1 rad/s, the couplers
     translate). Each time the mechanism is horizontal its mobility jumps from 1 to N + 1.

     Joints: all revolutes, as the benchmark has it: one per crank to the ground, one per coupler
     to its crank, and one closing each loop at the next crank's top. Each closing revolute repeats
     3 of its 5 rows (the out-of-plane ones, which the tree already holds), so 120 of the 605 joint
     rows are redundant: the solvers find them at set-up, name them once (`orthodyn info`) and give
     them a compliance of 1e-8 of their diagonal, which for exactly dependent rows is their removal
     (solvers/include/orthodyn/solvers/redundant_rows.h). Rods: 1/12 kg m^2 about the transverse
     axes, 1e-4 about their own (it does not act in plane motion). -->
<scene name="iftomm-a02-n40">
  <gravity xyz="0 -9.81 0"/>
  <body name="c0" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c1" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c2" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c3" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c4" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c5" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c6" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c7" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c8" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c9" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c10" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c11" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c12" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c13" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c14" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c15" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c16" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c17" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c18" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c19" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c20" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c21" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c22" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c23" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c24" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c25" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c26" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c27" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c28" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c29" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c30" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c31" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c32" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c33" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c34" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c35" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c36" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c37" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c38" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c39" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="c40" mass="1"><inertia com="0 0.5 0" ixx="0.0833333333333333" iyy="1e-4" izz="0.0833333333333333"/></body>
  <body name="k0" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k1" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k2" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k3" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k4" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k5" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k6" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k7" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k8" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k9" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k10" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k11" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k12" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k13" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k14" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k15" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k16" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k17" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k18" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k19" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k20" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k21" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k22" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k23" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k24" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k25" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k26" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k27" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k28" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k29" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k30" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k31" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k32" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k33" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k34" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k35" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k36" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k37" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k38" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <body name="k39" mass="1"><inertia com="0.5 0 0" ixx="1e-4" iyy="0.0833333333333333" izz="0.0833333333333333"/></body>
  <joint name="crank0" type="revolute" parent="world" child="c0" axis="0 0 1"><parent_frame xyz="0 0 0"/></joint>
  <joint name="crank1" type="revolute" parent="world" child="c1" axis="0 0 1"><parent_frame xyz="1 0 0"/></joint>
  <joint name="crank2" type="revolute" parent="world" child="c2" axis="0 0 1"><parent_frame xyz="2 0 0"/></joint>
  <joint name="crank3" type="revolute" parent="world" child="c3" axis="0 0 1"><parent_frame xyz="3 0 0"/></joint>
  <joint name="crank4" type="revolute" parent="world" child="c4" axis="0 0 1"><parent_frame xyz="4 0 0"/></joint>
  <joint name="crank5" type="revolute" parent="world" child="c5" axis="0 0 1"><parent_frame xyz="5 0 0"/></joint>
  <joint name="crank6" type="revolute" parent="world" child="c6" axis="0 0 1"><parent_frame xyz="6 0 0"/></joint>
  <joint name="crank7" type="revolute" parent="world" child="c7" axis="0 0 1"><parent_frame xyz="7 0 0"/></joint>
  <joint name="crank8" type="revolute" parent="world" child="c8" axis="0 0 1"><parent_frame xyz="8 0 0"/></joint>
  <joint name="crank9" type="revolute" parent="world" child="c9" axis="0 0 1"><parent_frame xyz="9 0 0"/></joint>
  <joint name="crank10" type="revolute" parent="world" child="c10" axis="0 0 1"><parent_frame xyz="10 0 0"/></joint>
  <joint name="crank11" type="revolute" parent="world" child="c11" axis="0 0 1"><parent_frame xyz="11 0 0"/></joint>
  <joint name="crank12" type="revolute" parent="world" child="c12" axis="0 0 1"><parent_frame xyz="12 0 0"/></joint>
  <joint name="crank13" type="revolute" parent="world" child="c13" axis="0 0 1"><parent_frame xyz="13 0 0"/></joint>
  <joint name="crank14" type="revolute" parent="world" child="c14" axis="0 0 1"><parent_frame xyz="14 0 0"/></joint>
  <joint name="crank15" type="revolute" parent="world" child="c15" axis="0 0 1"><parent_frame xyz="15 0 0"/></joint>
  <joint name="crank16" type="revolute" parent="world" child="c16" axis="0 0 1"><parent_frame xyz="16 0 0"/></joint>
  <joint name="crank17" type="revolute" parent="world" child="c17" axis="0 0 1"><parent_frame xyz="17 0 0"/></joint>
  <joint name="crank18" type="revolute" parent="world" child="c18" axis="0 0 1"><parent_frame xyz="18 0 0"/></joint>
  <joint name="crank19" type="revolute" parent="world" child="c19" axis="0 0 1"><parent_frame xyz="19 0 0"/></joint>
  <joint name="crank20" type="revolute" parent="world" child="c20" axis="0 0 1"><parent_frame xyz="20 0 0"/></joint>
  <joint name="crank21" type="revolute" parent="world" child="c21" axis="0 0 1"><parent_frame xyz="21 0 0"/></joint>
  <joint name="crank22" type="revolute" parent="world" child="c22" axis="0 0 1"><parent_frame xyz="22 0 0"/></joint>
  <joint name="crank23" type="revolute" parent="world" child="c23" axis="0 0 1"><parent_frame xyz="23 0 0"/></joint>
  <joint name="crank24" type="revolute" parent="world" child="c24" axis="0 0 1"><parent_frame xyz="24 0 0"/></joint>
  <joint name="crank25" type="revolute" parent="world" child="c25" axis="0 0 1"><parent_frame xyz="25 0 0"/></joint>
  <joint name="crank26" type="revolute" parent="world" child="c26" axis="0 0 1"><parent_frame xyz="26 0 0"/></joint>
  <joint name="crank27" type="revolute" parent="world" child="c27" axis="0 0 1"><parent_frame xyz="27 0 0"/></joint>
  <joint name="crank28" type="revolute" parent="world" child="c28" axis="0 0 1"><parent_frame xyz="28 0 0"/></joint>
  <joint name="crank29" type="revolute" parent="world" child="c29" axis="0 0 1"><parent_frame xyz="29 0 0"/></joint>
  <joint name="crank30" type="revolute" parent="world" child="c30" axis="0 0 1"><parent_frame xyz="30 0 0"/></joint>
  <joint name="crank31" type="revolute" parent="world" child="c31" axis="0 0 1"><parent_frame xyz="31 0 0"/></joint>
  <joint name="crank32" type="revolute" parent="world" child="c32" axis="0 0 1"><parent_frame xyz="32 0 0"/></joint>
  <joint name="crank33" type="revolute" parent="world" child="c33" axis="0 0 1"><parent_frame xyz="33 0 0"/></joint>
  <joint name="crank34" type="revolute" parent="world" child="c34" axis="0 0 1"><parent_frame xyz="34 0 0"/></joint>
  <joint name="crank35" type="revolute" parent="world" child="c35" axis="0 0 1"><parent_frame xyz="35 0 0"/></joint>
  <joint name="crank36" type="revolute" parent="world" child="c36" axis="0 0 1"><parent_frame xyz="36 0 0"/></joint>
  <joint name="crank37" type="revolute" parent="world" child="c37" axis="0 0 1"><parent_frame xyz="37 0 0"/></joint>
  <joint name="crank38" type="revolute" parent="world" child="c38" axis="0 0 1"><parent_frame xyz="38 0 0"/></joint>
  <joint name="crank39" type="revolute" parent="world" child="c39" axis="0 0 1"><parent_frame xyz="39 0 0"/></joint>
  <joint name="crank40" type="revolute" parent="world" child="c40" axis="0 0 1"><parent_frame xyz="40 0 0"/></joint>
  <joint name="coupler0" type="revolute" parent="c0" child="k0" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler1" type="revolute" parent="c1" child="k1" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler2" type="revolute" parent="c2" child="k2" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler3" type="revolute" parent="c3" child="k3" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler4" type="revolute" parent="c4" child="k4" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler5" type="revolute" parent="c5" child="k5" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler6" type="revolute" parent="c6" child="k6" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler7" type="revolute" parent="c7" child="k7" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler8" type="revolute" parent="c8" child="k8" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler9" type="revolute" parent="c9" child="k9" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler10" type="revolute" parent="c10" child="k10" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler11" type="revolute" parent="c11" child="k11" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler12" type="revolute" parent="c12" child="k12" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler13" type="revolute" parent="c13" child="k13" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler14" type="revolute" parent="c14" child="k14" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler15" type="revolute" parent="c15" child="k15" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler16" type="revolute" parent="c16" child="k16" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler17" type="revolute" parent="c17" child="k17" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler18" type="revolute" parent="c18" child="k18" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler19" type="revolute" parent="c19" child="k19" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler20" type="revolute" parent="c20" child="k20" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler21" type="revolute" parent="c21" child="k21" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler22" type="revolute" parent="c22" child="k22" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler23" type="revolute" parent="c23" child="k23" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler24" type="revolute" parent="c24" child="k24" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler25" type="revolute" parent="c25" child="k25" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler26" type="revolute" parent="c26" child="k26" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler27" type="revolute" parent="c27" child="k27" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler28" type="revolute" parent="c28" child="k28" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler29" type="revolute" parent="c29" child="k29" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler30" type="revolute" parent="c30" child="k30" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler31" type="revolute" parent="c31" child="k31" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler32" type="revolute" parent="c32" child="k32" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler33" type="revolute" parent="c33" child="k33" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler34" type="revolute" parent="c34" child="k34" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler35" type="revolute" parent="c35" child="k35" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler36" type="revolute" parent="c36" child="k36" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler37" type="revolute" parent="c37" child="k37" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler38" type="revolute" parent="c38" child="k38" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="coupler39" type="revolute" parent="c39" child="k39" axis="0 0 1"><parent_frame xyz="0 1 0"/></joint>
  <joint name="close0" type="revolute" parent="c1" child="k0" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close1" type="revolute" parent="c2" child="k1" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close2" type="revolute" parent="c3" child="k2" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close3" type="revolute" parent="c4" child="k3" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close4" type="revolute" parent="c5" child="k4" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close5" type="revolute" parent="c6" child="k5" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close6" type="revolute" parent="c7" child="k6" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close7" type="revolute" parent="c8" child="k7" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close8" type="revolute" parent="c9" child="k8" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close9" type="revolute" parent="c10" child="k9" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close10" type="revolute" parent="c11" child="k10" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close11" type="revolute" parent="c12" child="k11" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close12" type="revolute" parent="c13" child="k12" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close13" type="revolute" parent="c14" child="k13" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close14" type="revolute" parent="c15" child="k14" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close15" type="revolute" parent="c16" child="k15" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close16" type="revolute" parent="c17" child="k16" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close17" type="revolute" parent="c18" child="k17" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close18" type="revolute" parent="c19" child="k18" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close19" type="revolute" parent="c20" child="k19" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close20" type="revolute" parent="c21" child="k20" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close21" type="revolute" parent="c22" child="k21" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close22" type="revolute" parent="c23" child="k22" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close23" type="revolute" parent="c24" child="k23" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close24" type="revolute" parent="c25" child="k24" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close25" type="revolute" parent="c26" child="k25" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close26" type="revolute" parent="c27" child="k26" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close27" type="revolute" parent="c28" child="k27" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close28" type="revolute" parent="c29" child="k28" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close29" type="revolute" parent="c30" child="k29" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close30" type="revolute" parent="c31" child="k30" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close31" type="revolute" parent="c32" child="k31" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close32" type="revolute" parent="c33" child="k32" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close33" type="revolute" parent="c34" child="k33" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close34" type="revolute" parent="c35" child="k34" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close35" type="revolute" parent="c36" child="k35" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close36" type="revolute" parent="c37" child="k36" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close37" type="revolute" parent="c38" child="k37" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close38" type="revolute" parent="c39" child="k38" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <joint name="close39" type="revolute" parent="c40" child="k39" axis="0 0 1"><parent_frame xyz="0 1 0"/><child_frame xyz="1 0 0"/></joint>
  <state>
    <joint name="crank0" q="0" v="-1"/>
    <joint name="crank1" q="0" v="-1"/>
    <joint name="crank2" q="0" v="-1"/>
    <joint name="crank3" q="0" v="-1"/>
    <joint name="crank4" q="0" v="-1"/>
    <joint name="crank5" q="0" v="-1"/>
    <joint name="crank6" q="0" v="-1"/>
    <joint name="crank7" q="0" v="-1"/>
    <joint name="crank8" q="0" v="-1"/>
    <joint name="crank9" q="0" v="-1"/>
    <joint name="crank10" q="0" v="-1"/>
    <joint name="crank11" q="0" v="-1"/>
    <joint name="crank12" q="0" v="-1"/>
    <joint name="crank13" q="0" v="-1"/>
    <joint name="crank14" q="0" v="-1"/>
    <joint name="crank15" q="0" v="-1"/>
    <joint name="crank16" q="0" v="-1"/>
    <joint name="crank17" q="0" v="-1"/>
    <joint name="crank18" q="0" v="-1"/>
    <joint name="crank19" q="0" v="-1"/>
    <joint name="crank20" q="0" v="-1"/>
    <joint name="crank21" q="0" v="-1"/>
    <joint name="crank22" q="0" v="-1"/>
    <joint name="crank23" q="0" v="-1"/>
    <joint name="crank24" q="0" v="-1"/>
    <joint name="crank25" q="0" v="-1"/>
    <joint name="crank26" q="0" v="-1"/>
    <joint name="crank27" q="0" v="-1"/>
    <joint name="crank28" q="0" v="-1"/>
    <joint name="crank29" q="0" v="-1"/>
    <joint name="crank30" q="0" v="-1"/>
    <joint name="crank31" q="0" v="-1"/>
    <joint name="crank32" q="0" v="-1"/>
    <joint name="crank33" q="0" v="-1"/>
    <joint name="crank34" q="0" v="-1"/>
    <joint name="crank35" q="0" v="-1"/>
    <joint name="crank36" q="0" v="-1"/>
    <joint name="crank37" q="0" v="-1"/>
    <joint name="crank38" q="0" v="-1"/>
    <joint name="crank39" q="0" v="-1"/>
    <joint name="crank40" q="0" v="-1"/>
    <joint name="coupler0" q="0" v="1"/>
    <joint name="coupler1" q="0" v="1"/>
    <joint name="coupler2" q="0" v="1"/>
    <joint name="coupler3" q="0" v="1"/>
    <joint name="coupler4" q="0" v="1"/>
    <joint name="coupler5" q="0" v="1"/>
    <joint name="coupler6" q="0" v="1"/>
    <joint name="coupler7" q="0" v="1"/>
    <joint name="coupler8" q="0" v="1"/>
    <joint name="coupler9" q="0" v="1"/>
    <joint name="coupler10" q="0" v="1"/>
    <joint name="coupler11" q="0" v="1"/>
    <joint name="coupler12" q="0" v="1"/>
    <joint name="coupler13" q="0" v="1"/>
    <joint name="coupler14" q="0" v="1"/>
    <joint name="coupler15" q="0" v="1"/>
    <joint name="coupler16" q="0" v="1"/>
    <joint name="coupler17" q="0" v="1"/>
    <joint name="coupler18" q="0" v="1"/>
    <joint name="coupler19" q="0" v="1"/>
    <joint name="coupler20" q="0" v="1"/>
    <joint name="coupler21" q="0" v="1"/>
    <joint name="coupler22" q="0" v="1"/>
    <joint name="coupler23" q="0" v="1"/>
    <joint name="coupler24" q="0" v="1"/>
    <joint name="coupler25" q="0" v="1"/>
    <joint name="coupler26" q="0" v="1"/>
    <joint name="coupler27" q="0" v="1"/>
    <joint name="coupler28" q="0" v="1"/>
    <joint name="coupler29" q="0" v="1"/>
    <joint name="coupler30" q="0" v="1"/>
    <joint name="coupler31" q="0" v="1"/>
    <joint name="coupler32" q="0" v="1"/>
    <joint name="coupler33" q="0" v="1"/>
    <joint name="coupler34" q="0" v="1"/>
    <joint name="coupler35" q="0" v="1"/>
    <joint name="coupler36" q="0" v="1"/>
    <joint name="coupler37" q="0" v="1"/>
    <joint name="coupler38" q="0" v="1"/>
    <joint name="coupler39" q="0" v="1"/>
  </state>
  <integrator name="dopri5" h="1e-3" rtol="1e-8" atol="1e-9"/>
  <duration value="20"/>
  <output joints="crank0"/>
  <reference kind="published"
             source="IFToMM library of computational benchmark problems, A02 N four-bar mechanism (N = 40), ADAMS solution, 6 digits"
             measure="The largest distance |B0 - B0_published| (m) at t = 1, 5, 10, 20 s, B0 the top of the first crank.">
    <value t="1" body="c0" point="0 1 0" position="-1.15357e-1 -9.93324e-1 0"/>
    <value t="5" body="c0" point="0 1 0" position="-5.40191e-1 -8.41543e-1 0"/>
    <value t="10" body="c0" point="0 1 0" position="1.80513e-1 9.83573e-1 0"/>
    <value t="20" body="c0" point="0 1 0" position="4.10902e-1 9.11679e-1 0"/>
  </reference>
</scene>
