<?xml version="1.0"?>
<!-- validation/force: a Lambertian plate emitting W = 100 W from its front
     face (+z).  Reference: F = -(2/3)(W/c) n, torque 0 about its centre
     (docs/theory.md, Eq. 9). -->
<scene>
  <material name="black" emissivity="1"/>
  <spacecraft mass="1" center-of-mass="0 0 0"/>
  <part name="plate" material="black" sides="front" power="100">
    <rectangle size="1 1" divisions="8 8"/>
  </part>
</scene>
