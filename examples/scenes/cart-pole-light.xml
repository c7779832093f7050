<?xml version="1.0"?>
<!-- The light cart-pole: a cart of 1e-6 kg on a rail along x, a massless 1 m pole hinged to it about
     y with a 1 kg mass at its tip, released at rest with the pole horizontal (along +x) under
     gravity (-z), 1 s. With almost no cart mass the tip falls nearly straight down and the cart
     whips under it as the pole passes the vertical: a badly conditioned mass matrix. The cart is a
     particle (its prismatic joint leaves it no rotation); the tip mass is a ball of 1e-6 kg m²
     (radius 1.6 mm). No published solution: the reference is the same scene run by dopri5 at a much
     tighter tolerance (a self-reference, labelled so in the report). -->
<scene name="cart-pole-light">
  <gravity xyz="0 0 -9.81"/>
  <body name="cart" mass="1e-6"/>
  <body name="pole" mass="1">
    <inertia com="1 0 0" ixx="1e-6" iyy="1e-6" izz="1e-6"/>
  </body>
  <joint name="rail" type="prismatic" parent="world" child="cart" axis="1 0 0"/>
  <joint name="hinge" type="revolute" parent="cart" child="pole" axis="0 1 0"/>
  <!-- Fixed steps struggle where the pole passes the vertical (t = 0.4515): RATTLE at h = 1e-4
       stops there (Newton does not converge), at h = 1e-5 it gets through 4e-2 off the
       self-reference; with error control it is 9e-5 off in 0.02 s of CPU. -->
  <integrator name="rattle" h="1e-4" rtol="1e-6" atol="1e-8"/>
  <duration value="1"/>
  <output joints="rail hinge"/>
  <reference kind="self" times="0.5 1"
             source="Self-reference: this scene run by dopri5 at rtol 1e-12, atol 1e-14 (not an independent solution)"
             measure="The largest difference of any body coordinate (R entries, positions in m) from the self-reference at t = 0.5 and 1 s.">
    <self name="dopri5" h="1e-5" rtol="1e-12" atol="1e-14"/>
  </reference>
</scene>
