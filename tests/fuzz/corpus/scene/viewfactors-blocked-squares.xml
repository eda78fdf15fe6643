<?xml version="1.0"?>
<!-- validation/viewfactors: unit squares at z = 0 and z = 1 with a 0.4 m square
     blocker centred between them at z = 0.5: against a quadrature of the
     shadowed kernel in validate.py. -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="a" material="black" sides="front"><rectangle size="1 1" divisions="10 10"/></part>
  <part name="blocker" material="black" sides="none" translate="0 0 0.5">
    <rectangle size="0.4 0.4" divisions="4 4"/></part>
  <part name="b" material="black" sides="front" rotate="1 0 0 180" translate="0 0 1">
    <rectangle size="1 1" divisions="10 10"/></part>
</scene>
