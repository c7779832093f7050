<?xml version="1.0"?>
<!-- Andrews' squeezing mechanism (Test Set for IVP Solvers, Bari; Hairer & Wanner, Solving ODEs II
     §VII.7): seven planar bodies in absolute coordinates, a driving torque on the crank and a stiff
     spring. Each body's frame sits at its hinge with x along the angle the test set names, so the
     tree joints' coordinates are the test set's q = (beta, Theta, gamma, Phi, delta, Omega,
     epsilon): Theta, Phi and Omega are relative angles (bodies 2, 4, 6 turn by beta + Theta,
     delta + Phi, epsilon + Omega). The three chains meet at the point E.

     Why 7 revolutes and 3 point_on_line closures: a spatial revolute already keeps its body in the
     plane (5 rows), so closing a planar loop with a fourth revolute, or a spherical joint, repeats
     rows the tree holds (redundant rows, a singular KKT matrix). A point_on_line whose line is
     along z has only the 2 in-plane rows each loop needs: 35 + 6 = 41 independent rows on 7 bodies
     (42 coordinates), 1 degree of freedom.

     Centres of mass from the test set's mass matrix (deTestSet, Ex_andrews.f): body 2's at da from
     F towards E, body 4's and 6's at e - ea and zf - fa from their hinges; bodies 1, 3, 5, 7 turn
     about fixed hinges, where only the distance of the centre (ra, |(sa, sb)|, |(ta, tb)|,
     |(ua, ub)|) enters. Inertias: izz = i_k about the centre of mass; the x and y moments do not
     act in plane motion (set equal to izz, a physical tensor). No gravity. -->
<scene name="andrews">
  <gravity xyz="0 0 0"/>
  <body name="b1" mass="0.04325"><inertia com="0.00092 0 0" ixx="2.194e-6" iyy="2.194e-6" izz="2.194e-6"/></body>
  <body name="b2" mass="0.00365"><inertia com="-0.0115 0 0" ixx="4.410e-7" iyy="4.410e-7" izz="4.410e-7"/></body>
  <body name="b3" mass="0.02373"><inertia com="0.01874 0.01043 0" ixx="5.255e-6" iyy="5.255e-6" izz="5.255e-6"/></body>
  <body name="b4" mass="0.00706"><inertia com="0 -0.00579 0" ixx="5.667e-7" iyy="5.667e-7" izz="5.667e-7"/></body>
  <body name="b5" mass="0.07050"><inertia com="0.02308 0.00916 0" ixx="1.169e-5" iyy="1.169e-5" izz="1.169e-5"/></body>
  <body name="b6" mass="0.00706"><inertia com="0.00579 0 0" ixx="5.667e-7" iyy="5.667e-7" izz="5.667e-7"/></body>
  <body name="b7" mass="0.05498"><inertia com="0.01228 0.00449 0" ixx="1.912e-5" iyy="1.912e-5" izz="1.912e-5"/></body>

  <!-- O = origin, B = (xb, yb), A = (xa, ya); F = (rr, 0) on body 1, G = (zt, 0) on body 5,
       H = (0, -u) on body 7. -->
  <joint name="beta" type="revolute" parent="world" child="b1" axis="0 0 1"/>
  <joint name="Theta" type="revolute" parent="b1" child="b2" axis="0 0 1">
    <parent_frame xyz="0.007 0 0"/>
  </joint>
  <joint name="gamma" type="revolute" parent="world" child="b3" axis="0 0 1">
    <parent_frame xyz="-0.03635 0.03273 0"/>
  </joint>
  <joint name="delta" type="revolute" parent="world" child="b5" axis="0 0 1">
    <parent_frame xyz="-0.06934 -0.00227 0"/>
  </joint>
  <joint name="Phi" type="revolute" parent="b5" child="b4" axis="0 0 1">
    <parent_frame xyz="0.04 0 0"/>
  </joint>
  <joint name="epsilon" type="revolute" parent="world" child="b7" axis="0 0 1">
    <parent_frame xyz="-0.06934 -0.00227 0"/>
  </joint>
  <joint name="Omega" type="revolute" parent="b7" child="b6" axis="0 0 1">
    <parent_frame xyz="0 -0.04 0"/>
  </joint>
  <!-- E = (0, -ss) on body 3 meets E = (-d, 0) on body 2, (0, -e) on body 4, (zf, 0) on body 6
       (the test set's g1..g6). -->
  <joint name="E2" type="point_on_line" parent="b3" child="b2" axis="0 0 1">
    <parent_frame xyz="0 -0.035 0"/>
    <child_frame xyz="-0.028 0 0"/>
  </joint>
  <joint name="E4" type="point_on_line" parent="b3" child="b4" axis="0 0 1">
    <parent_frame xyz="0 -0.035 0"/>
    <child_frame xyz="0 -0.02 0"/>
  </joint>
  <joint name="E6" type="point_on_line" parent="b3" child="b6" axis="0 0 1">
    <parent_frame xyz="0 -0.035 0"/>
    <child_frame xyz="0.02 0 0"/>
  </joint>

  <!-- The spring from D = (sd, -sc) on body 3 to C = (xc, yc): c0 = 4530 N/m, l0 = 0.07785 m. -->
  <point_spring_damper name="spring" body_a="b3" point_a="0.02 -0.018 0" body_b="world"
                       point_b="0.014 0.072 0" stiffness="4530" rest_length="0.07785"/>
  <effort name="mom" joint="beta" value="0.033"/>

  <state>
    <joint name="beta" q="-0.0617138900142764496358948458001"/>
    <joint name="Theta" q="0"/>
    <joint name="gamma" q="0.455279819163070380255912382449"/>
    <joint name="Phi" q="0.222668390165885884674473185609"/>
    <joint name="delta" q="0.487364979543842550225598953530"/>
    <joint name="Omega" q="-0.222668390165885884674473185609"/>
    <joint name="epsilon" q="1.23054744454982119249735015568"/>
  </state>
  <integrator name="dopri5" h="1e-5" rtol="1e-8" atol="1e-10"/>
  <duration value="0.03"/>
  <output joints="beta Theta gamma Phi delta Omega epsilon"/>

  <reference kind="published" error="relative"
             source="Test Set for IVP Solvers (Bari), problem ANDREWS: PSIDE at tolerance 1e-14; Hairer and Wanner, Solving ODEs II, VII.7"
             measure="The largest relative error of the seven angles (beta, Theta, gamma, Phi, delta, Omega, epsilon) at t = 0.03 s, the test set's score being -log10 of it.">
    <value t="0.03" joint="beta" q="15.81077119629904"/>
    <value t="0.03" joint="Theta" q="-15.75637105984298"/>
    <value t="0.03" joint="gamma" q="0.04082224013073101"/>
    <value t="0.03" joint="Phi" q="-0.5347301163226948"/>
    <value t="0.03" joint="delta" q="0.5244099658805304"/>
    <value t="0.03" joint="Omega" q="0.5347301163226948"/>
    <value t="0.03" joint="epsilon" q="1.048080741042263"/>
  </reference>
</scene>
