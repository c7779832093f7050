<?xml version="1.0"?>
<!-- A free asymmetric body, inertia diag(1, 2, 3), spinning near its intermediate axis: omega0 =
     (0.02, 1, 0.02) rad/s, close to the separatrix, so it flips over (the tennis-racket effect: the
     body momentum m_y goes from +2 to -2 near t = 9.5 s; the period of m is 34.3 s), 20 s. Free:
     no joint, no gravity. -->
<scene name="torque-free-body">
  <gravity xyz="0 0 0"/>
  <body name="racket" mass="1" omega="0.02 1 0.02">
    <inertia ixx="1" iyy="2" izz="3"/>
  </body>
  <integrator name="rattle" h="1e-2"/>
  <duration value="20"/>
  <output bodies="racket"/>
  <reference kind="exact" solution="torque-free-body" body="racket" times="5 10 15 20"
             source="Euler's equations solved by Jacobi's elliptic functions (Landau and Lifshitz, Mechanics 37; core/torque_free_body.h), checked against a tight integration"
             measure="The largest |m(t) - m_exact(t)| / |m(0)| at t = 5, 10, 15, 20 s, m the body-axes angular momentum."/>
</scene>
