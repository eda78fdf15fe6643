<?xml version="1.0"?>
<!-- validation/force: radiosity between concentric spheres.  The inner sphere
     (r1 = 0.5 m, rho_d = 0.4) emits 100 W; the outer one (r2 = 1 m, inside
     face, rho_d = 0.7) emits nothing.  Reference: the two-surface radiosity
     balance with F12 = 1, F21 = A1/A2, F22 = 1 - A1/A2 (validate.py), with
     the tessellated areas. -->
<scene>
  <material name="inner" diffuse="0.4"/>
  <material name="outer" diffuse="0.7"/>
  <spacecraft mass="1"/>
  <part name="inner" material="inner" power="100">
    <sphere radius="0.5" segments="48" divisions="24"/>
  </part>
  <part name="outer" material="outer" sides="back">
    <sphere radius="1.0" segments="64" divisions="32"/>
  </part>
</scene>
