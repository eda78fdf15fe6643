<?xml version="1.0"?>
<!-- validation/viewfactors: coaxial parallel disks r1 = 0.5 m, r2 = 0.8 m at
     h = 0.6 m (catalogue C-41), 256 segments. -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="d1" material="black" sides="front"><disk radius="0.5" segments="256" rings="6"/></part>
  <part name="d2" material="black" sides="front" rotate="1 0 0 180" translate="0 0 0.6">
    <disk radius="0.8" segments="256" rings="8"/></part>
</scene>
