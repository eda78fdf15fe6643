<?xml version="1.0" encoding="UTF-8"?>
<!-- tests/pointlike: source generators on a rotated cylinder and a plate -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="rtg" material="m" rotate="0 1 0 90" translate="1 2 3">
    <cylinder radius="0.2" length="1.0" caps="both" translate="0 0 0.1"/>
  </part>
  <part name="plate" material="m" sides="both" translate="0 0 -2">
    <rectangle size="1 0.5" divisions="3 2"/>
  </part>
  <pointlike>
    <sources name="lamb" type="lambertian" part="rtg" power="30" rings="3" per-ring="5"/>
    <sources name="iso" type="isotropic" part="rtg" power="8" rings="4"/>
    <source name="one" type="lambertian" power="2" position="0 0 5" normal="0 0 -1"/>
    <sources name="cyl" type="cylindrical" part="rtg" power="5"/>
    <sources name="wall" type="lambertian" part="plate" power="12" at="facet-centroids"/>
  </pointlike>
</scene>
