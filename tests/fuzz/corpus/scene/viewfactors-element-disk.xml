<?xml version="1.0"?>
<!-- validation/viewfactors: a 2 mm square element (front +z) under a parallel
     disk r = 0.7 m at h = 0.5 m: on the axis, and 0.4 m off the axis. -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="on-axis" material="black" sides="front"><rectangle size="0.002 0.002"/></part>
  <part name="off-axis" material="black" sides="front" translate="0.4 0 0">
    <rectangle size="0.002 0.002"/></part>
  <part name="disk" material="black" sides="front" rotate="1 0 0 180" translate="0 0 0.5">
    <disk radius="0.7" segments="256" rings="2"/></part>
</scene>
