<?xml version="1.0" encoding="UTF-8"?>
<!--
  validation/pointlike: where both methods must agree.  A small Lambertian
  plate (2 cm square, front +z, 10 W) modelled by one Lambertian pointlike
  source at its centre, emitting onto a black plate (1 m square, tilted by
  30 degrees, 0.8 m to the side and 1.5 m up) that only absorbs
  (sides="none").  `recoil solve` uses the part's power, `recoil pointlike`
  the source.
-->
<scene>
  <material name="black" emissivity="1"/>
  <spacecraft mass="100"/>
  <part name="emitter" material="black" sides="front" power="10">
    <rectangle size="0.02 0.02"/>
  </part>
  <part name="receiver" material="black" sides="none" rotate="0 1 0 30" translate="0.8 0 1.5">
    <rectangle size="1 1"/>
  </part>
  <pointlike>
    <source name="plate" type="lambertian" power="10" position="0 0 0" normal="0 0 1"
            part="emitter"/>
  </pointlike>
</scene>
