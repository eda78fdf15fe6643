<?xml version="1.0" encoding="UTF-8"?>
<!--
  validation/pointlike: fe-plate.xml with a reflecting receiver (diffuse 0.5,
  specular 0.2 with shininess 3 on both faces): one reflection step of the
  pointlike method against the finite-element model truncated to one
  reflection (recoil compare, column "FE (1 refl.)").
-->
<scene>
  <material name="black" emissivity="1"/>
  <material name="grey" diffuse="0.5" specular="0.2" phong="3"/>
  <spacecraft mass="100"/>
  <part name="emitter" material="black" sides="front" power="10">
    <rectangle size="0.02 0.02"/>
  </part>
  <part name="receiver" material="grey" sides="both" rotate="0 1 0 30" translate="0.8 0 1.5">
    <rectangle size="1 1"/>
  </part>
  <pointlike>
    <source name="plate" type="lambertian" power="10" position="0 0 0" normal="0 0 1"
            part="emitter"/>
  </pointlike>
</scene>
