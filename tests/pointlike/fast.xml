<?xml version="1.0" encoding="UTF-8"?>
<!-- tests/pointlike: the farfield reflection path against the exact one
     (test_pl_fast.c): a floor and a tilted wall that see each other, a box
     between them that casts shadows, a glossy (phong 100) and a matte
     (phong 3) material, three kinds of source. -->
<scene>
  <material name="matte" diffuse="0.5" specular="0.2" phong="3"/>
  <material name="glossy" diffuse="0.1" specular="0.6" phong="100"/>
  <part name="floor" material="matte" sides="both">
    <rectangle size="2 2" divisions="4 4"/>
  </part>
  <part name="wall" material="glossy" rotate="1 0 0 -70" translate="0 1.2 0.8">
    <rectangle size="2 1.2" divisions="4 2"/>
  </part>
  <part name="box" material="matte" translate="0.3 0.1 0.35">
    <box size="0.4 0.4 0.4"/>
  </part>
  <pointlike>
    <source name="lamp" type="lambertian" power="10" position="-0.4 -0.5 1.4" normal="0.2 0.3 -1"/>
    <source name="bulb" type="isotropic" power="5" position="0.6 -0.3 0.9"/>
    <source name="rod" type="cylindrical" power="8" from="-0.8 -0.7 0.5" to="0.8 -0.7 0.6"/>
  </pointlike>
</scene>
