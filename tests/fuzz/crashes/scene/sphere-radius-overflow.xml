<?xml version="1.0"?>
<!-- validation/force: radiosity between ric spheres.  The inner sphere
     (r1 = 0.5 m, rho_-->
<scene>
  <material name="inner" diffuse="0.4"/>
  <material name="outer" diffuse="0.7"/>
  <spacecraft mass="1"/>
  <part name="inner" material="inner" power="100">
    <sphere radius="44444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444444440.5" segments="48" divisions="25"/>
  </part>
  <part name="outer" material="outer" sides="back">
    <sphere radius="1.0" segments="43" divisions="33"/>
  </part>
</scene>
