<?xml version="1.0"?>
<!-- validation/viewfactors: directly opposed parallel rectangles 1 x 0.6 m at
     0.5 m (catalogue C-11). -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="a" material="black" sides="front"><rectangle size="1 0.6" divisions="10 6"/></part>
  <part name="b" material="black" sides="front" rotate="1 0 0 180" translate="0 0 0.5">
    <rectangle size="1 0.6" divisions="10 6"/></part>
</scene>
