<?xml version="1.0"?>
<!-- IFToMM benchmark A01, the planar simple pendulum: a 1 kg point mass on a massless 1 m link,
     gravity 9.81 in -y, released at rest from the horizontal (x = -1), 2000 s.

     The bob is a small ball (isotropic inertia 4e-4 kg m², a 1 kg sphere of radius 3.2 cm) held by a
     distance joint at its centre: a particle with no rotational inertia does not simulate on a
     distance joint (its rotation would be free and massless), and with the rod's force and gravity
     both through the centre the ball never turns, so its centre moves exactly as the point mass. -->
<scene name="iftomm-a01">
  <gravity xyz="0 -9.81 0"/>
  <body name="bob" mass="1" xyz="-1 0 0">
    <inertia ixx="4e-4" iyy="4e-4" izz="4e-4"/>
  </body>
  <joint name="link" type="distance" parent="world" child="bob">
    <param name="length" value="1"/>
  </joint>
  <integrator name="dopri5" h="1e-3" rtol="1e-10" atol="1e-12"/>
  <duration value="2000"/>
  <output bodies="bob"/>
  <reference kind="exact" solution="simple-pendulum" body="bob" pivot="0 0 0" times="2000"
             source="IFToMM A01 (library of computational benchmark problems); exact phi(t) = -2 asin(sqrt(m) sn(K(m) - omega0 t | m)), m = 1/2: (0.814603068589032, -0.580018827836935) at t = 2000 s"
             measure="The distance |p - p_exact| (m) between the bob and the exact point at t = 2000 s."/>
</scene>
