<?xml version="1.0"?>
<!-- A torque-free symmetric top (DESIGN.md §1, the paper's example): inertia diag(2, 2, 3.5) about
     a fixed point at its centre of mass, body angular velocity (0.3, -1.1, 2.0), 10 s. -->
<scene name="symmetric-top">
  <gravity xyz="0 0 0"/>
  <body name="top" mass="1">
    <inertia ixx="2" iyy="2" izz="3.5"/>
  </body>
  <joint name="pivot" type="spherical" parent="world" child="top"/>
  <state>
    <joint name="pivot" q="0 0 0" v="0.3 -1.1 2.0"/>
  </state>
  <integrator name="rattle" h="1e-2"/>
  <duration value="10"/>
  <output bodies="top"/>
  <reference kind="exact" solution="symmetric-top" body="top" times="10"
             source="Closed form R(t) = exp(t j(L)/A) R0 exp(t (1/C - 1/A) C omega0_3 j(e3)) (shared/references/README.md 1; DESIGN.md 1)"
             measure="The Frobenius norm of R(10) - R_exact(10), the top's rotation against the closed form."/>
</scene>
