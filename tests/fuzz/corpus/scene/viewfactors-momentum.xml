<?xml version="1.0"?>
<!-- validation/viewfactors: escape momentum. A free plate: e = (2/3) n; a
     closed box radiating inwards: no escape at all; a plate facing a
     parallel black plate 1 m x 1 m at 0.5 m: e_z = 2/3 - p (quadrature). -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="free" material="black" sides="front" rotate="1 0 0 90" translate="0 -20 0">
    <rectangle size="1 1" divisions="4 4"/></part>
  <part name="box" material="black" sides="back" translate="0 20 0">
    <box size="1 0.8 0.6" divisions="4"/></part>
  <part name="emitter" material="black" sides="front" translate="20 0 0">
    <rectangle size="1 1" divisions="8 8"/></part>
  <part name="receiver" material="black" sides="none" translate="20 0 0.5">
    <rectangle size="1 1" divisions="8 8"/></part>
</scene>
