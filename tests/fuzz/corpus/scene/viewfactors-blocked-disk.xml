<?xml version="1.0"?>
<!-- validation/viewfactors: a 2 mm element (front +z) sees a disk r_t = 1 m at
     h_t = 1 m behind a coaxial blocking disk r_b = 0.2 m at h_b = 0.5 m:
     F = r_t^2/(r_t^2 + h_t^2) - r_b^2/(r_b^2 + h_b^2) (the blocker's shadow
     cone lies inside the target). -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="element" material="black" sides="front"><rectangle size="0.002 0.002"/></part>
  <part name="blocker" material="black" sides="none" translate="0 0 0.5">
    <disk radius="0.2" segments="256" rings="4"/></part>
  <part name="target" material="black" sides="front" rotate="1 0 0 180" translate="0 0 1">
    <disk radius="1" segments="256" rings="2"/></part>
</scene>
