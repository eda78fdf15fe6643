<?xml version="1.0" encoding="UTF-8"?>
<!--
  validation/pointlike: a Lambertian point source of 100 W on the axis of a
  black disk (radius 1 m, 64 segments: a regular 64-gon of circumradius 1 m)
  at height h = 0.5 m, facing it.
-->
<scene>
  <material name="black" emissivity="1"/>
  <spacecraft mass="10"/>
  <part name="disk" material="black">
    <disk radius="1.0" segments="64" rings="4"/>
  </part>
  <pointlike>
    <source name="lamb" type="lambertian" power="100" position="0 0 0.5" normal="0 0 -1"/>
  </pointlike>
</scene>
