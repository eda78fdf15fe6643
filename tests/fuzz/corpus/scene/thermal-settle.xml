<?xml version="1.0"?>
<!-- validation/thermal: an open box corner with conduction, a <conductor>,
     a fixed-temperature wall, diffuse and specular optics and sunlight; a
     transient from 250 K run for many time constants must end at the steady
     steady state of `solve` in thermal mode. -->
<scene>
  <material name="wall" diffuse="0.3" specular="0.2" phong="20" solar-absorptance="0.5"
            conductivity="50" density="2700" specific-heat="900" thickness="0.001"/>
  <material name="black" emissivity="0.9" conductivity="10" density="1000"
            specific-heat="1000" thickness="0.001"/>
  <spacecraft mass="10"/>
  <environment sink-temperature="2.7"><sun direction="0.3 0.2 1" flux="1000"/></environment>
  <part name="floor" material="wall" power="20"><rectangle size="1 1" divisions="4 4"/></part>
  <part name="wall" material="black" rotate="1 0 0 90" translate="0 0.5 0.5">
    <rectangle size="1 1" divisions="4 4"/>
  </part>
  <part name="hot" material="black" temperature="350" rotate="0 1 0 -90" translate="-0.5 0 0.5">
    <rectangle size="1 1" divisions="3 3"/>
  </part>
  <conductor from="floor" to="wall" conductance="0.5"/>
</scene>
