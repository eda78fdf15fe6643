<?xml version="1.0" encoding="UTF-8"?>
<!--
  validation/pointlike: an isotropic point source of 100 W at the centre of a
  closed sphere (radius 1 m) that radiates from its inside (sides="back"),
  grey with diffuse and specular reflection: everything arrives at the
  sphere and, by symmetry, the net force vanishes.
-->
<scene>
  <material name="grey" diffuse="0.3" specular="0.2" phong="3"/>
  <part name="shell" material="grey" sides="back">
    <sphere radius="1.0" segments="20" divisions="10"/>
  </part>
  <pointlike>
    <source name="iso" type="isotropic" power="100" position="0 0 0"/>
  </pointlike>
</scene>
