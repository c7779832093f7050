<?xml version="1.0"?>
<!-- The heavy top of Brüls, Cardona and Arnold (Mech. Mach. Theory 48, 2012): 15 kg, its centre of
     mass 1 m from the fixed point along the body y axis, a fast spin (150 rad/s) about that axis.
     A Lagrange top whose every nutation brings the axis within about 7e-7 rad of hanging straight
     down. The spherical joint's v is the body angular velocity (in the child's axes). -->
<scene name="heavy-top">
  <gravity xyz="0 0 -9.81"/>
  <body name="top" mass="15">
    <inertia com="0 1 0" ixx="0.234375" iyy="0.46875" izz="0.234375"/>
  </body>
  <joint name="pivot" type="spherical" parent="world" child="top"/>
  <state>
    <joint name="pivot" q="0 0 0" v="0 150 -4.61538"/>
  </state>
  <integrator name="dopri5" h="1e-5" rtol="1e-10" atol="1e-12"/>
  <duration value="0.01"/>
  <output bodies="top"/>
  <reference kind="published"
             source="O. Brüls, A. Cardona, M. Arnold, Lie group generalized-alpha time integration of constrained flexible multibody systems, Mech. Mach. Theory 48 (2012): converged to 14 digits by a Lie-group RK4"
             measure="|omega_y - 149.8473939540758| at t = 0.01 s, the world y component of the top's angular velocity (rad/s).">
    <value t="0.01" body="top" axis="y" omega="149.8473939540758"/>
  </reference>
</scene>
