<?xml version="1.0"?>
<!-- validation/force: a small black emitter (2 cm square, front +x, 1 W)
     1 m in front of a large mirror (200 m x 200 m, specular 1, phong 1e6)
     whose plane x - z = 1 makes 45 degrees with the emitter.  Reference in
     validate.py: the emitted momentum with the part that meets the mirror
     reflected, omega' = omega - 2 (omega.n) n. -->
<scene>
  <material name="black" emissivity="1"/>
  <material name="mirror" specular="1" phong="1e6"/>
  <spacecraft mass="1"/>
  <part name="emitter" material="black" sides="front" power="1" rotate="0 1 0 90">
    <rectangle size="0.02 0.02" divisions="2 2"/>
  </part>
  <!-- rectangle front +z rotated by -135 deg about y: normal (-1, 0, 1)/sqrt 2,
       towards the emitter; centred on the plane x - z = 1 at (1, 0, 0) -->
  <part name="mirror" material="mirror" sides="front" rotate="0 1 0 -45" translate="1 0 0">
    <rectangle size="200 200" divisions="4 4"/>
  </part>
</scene>
