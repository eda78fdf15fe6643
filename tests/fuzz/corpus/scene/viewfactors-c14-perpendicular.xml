<?xml version="1.0"?>
<!-- validation/viewfactors: perpendicular rectangles with a common edge of
     length l = 1 m along x: a (width w = 0.8 m along y, front +z) and b
     (height h = 0.5 m along z, front +y) (catalogue C-14). -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="a" material="black" sides="front" translate="0 0.4 0">
    <rectangle size="1 0.8" divisions="10 8"/></part>
  <part name="b" material="black" sides="front" rotate="1 0 0 -90" translate="0 0 0.25">
    <rectangle size="1 0.5" divisions="10 5"/></part>
</scene>
