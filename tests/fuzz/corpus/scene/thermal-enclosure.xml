<?xml version="1.0"?>
<!-- validation/thermal: an isothermal closed enclosure (unit cube, six walls
     of different diffuse and specular reflectances, fronts inward), every wall
     held at 300 K.  Reference: zero net force exactly (nothing escapes), and
     each wall in radiative equilibrium (Kirchhoff: it absorbs what it emits,
     so the heat that holds it is 0). -->
<scene>
  <material name="m1" diffuse="0.5" specular="0" phong="1e+06"/>
  <material name="m2" diffuse="0.2" specular="0.3" phong="10"/>
  <material name="m3" diffuse="0" specular="0.6" phong="10"/>
  <material name="m4" diffuse="0.7" specular="0.1" phong="1e+06"/>
  <material name="m5" diffuse="0.1" specular="0" phong="1e+06"/>
  <material name="m6" diffuse="0.3" specular="0.3" phong="1e+06"/>
  <spacecraft mass="1"/>
  <part name="bottom" material="m1" sides="front" temperature="300" translate="0 0 -0.5">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="top" material="m2" sides="front" temperature="300" rotate="1 0 0 180" translate="0 0 0.5">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="xminus" material="m3" sides="front" temperature="300" rotate="0 1 0 90" translate="-0.5 0 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="xplus" material="m4" sides="front" temperature="300" rotate="0 1 0 -90" translate="0.5 0 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="yminus" material="m5" sides="front" temperature="300" rotate="1 0 0 -90" translate="0 -0.5 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="yplus" material="m6" sides="front" temperature="300" rotate="1 0 0 90" translate="0 0.5 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
</scene>
