<?xml version="1.0"?>
<!-- validation/thermal: a radiating strip (fin) 1 m x 0.01 m, k = 400 W/(m K),
     t = 10 mm (k t = 4 W/K), eps = 0.8 on both faces, held at 300 K at x = 0
     by a fixed root part coupled through a large <conductor> (1000 W/K).
     Reference: k t T'' = 2 eps sigma (T^4 - T_s^4), T(0) = 300 K, T'(1) = 0,
     by finite differences in validate.py.  The coupling (Eq. T4) pins the strip
     facets whose centroid lies within their own longest edge of the closest
     approach, so the strip is graded: 0.5 mm cells over its first 1 cm,
     2.5 mm cells to 5 cm (both shorter than their distance to the root
     beyond the first millimetre), then the cells that validate.py refines
     (the third rectangle's divisions). -->
<scene>
  <material name="fin" diffuse="0.2" specular="0" conductivity="400" thickness="0.01"/>
  <material name="root" emissivity="1"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="2.7"/>
  <part name="root" material="root" sides="none" temperature="300">
    <rectangle size="0.01 0.01" divisions="1 20" translate="-0.005 0.005 0"/>
  </part>
  <part name="strip" material="fin">
    <rectangle size="0.01 0.01" divisions="20 20" translate="0.005 0.005 0"/>
    <rectangle size="0.04 0.01" divisions="16 20" translate="0.03 0.005 0"/>
    <rectangle size="0.95 0.01" divisions="40 20" translate="0.525 0.005 0"/>
  </part>
  <conductor from="root" to="strip" conductance="1000"/>
</scene>
