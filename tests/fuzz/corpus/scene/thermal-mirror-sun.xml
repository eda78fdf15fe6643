<?xml version="1.0"?>
<!-- validation/thermal: the specular bounce of sunlight.  The Sun at +z
     lights a 1 m x 1 m mirror (specular 1, solar absorptance 0, held at
     300 K) tilted 45 degrees (normal (-1, 0, 1)/sqrt 2), which sends the
     beam along -x onto a black plate (solar absorptance 1) 2 m away, facing
     +x and seen edge-on by the Sun.  References with P = S A cos 45:
     the mirror's solar force (P/c)(1, 0, -1) (the beam arriving along -z and
     leaving along -x), the plate's (P/c)(-1, 0, 0), the plate absorbs P. -->
<scene>
  <material name="mirror" diffuse="0" specular="1" solar-absorptance="0"/>
  <material name="black" emissivity="1" solar-absorptance="1"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="2.7"><sun direction="0 0 1" flux="1000"/></environment>
  <part name="mirror" material="mirror" temperature="300" rotate="0 1 0 -45">
    <rectangle size="1 1" divisions="4 4"/>
  </part>
  <part name="plate" material="black" sides="front" rotate="0 1 0 90" translate="-2 0 0">
    <rectangle size="3 3" divisions="6 6"/>
  </part>
</scene>
