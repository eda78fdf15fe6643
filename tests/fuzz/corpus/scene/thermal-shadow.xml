<?xml version="1.0"?>
<!-- validation/thermal: shadowing.  A 1 m x 1 m plate (8 x 8 cells) in
     sunlight at 30 degrees in the xz-plane, under a 0.25 m x 0.25 m blocker
     (fixed at 100 K, radiating from both faces) at height H = 0.25 / tan 30 deg, x in
     [0.125, 0.375], y in [-0.125, 0.125]: its shadow covers exactly the
     2 x 2 cells x, y in [-0.125, 0.125].  Reference: the plate receives
     S cos 30 (1 - 0.0625) W, the blocker S cos 30 x 0.0625 W. -->
<scene>
  <material name="black" emissivity="0.9"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="0">
    <sun direction="0.5 0 0.86602540378443865" flux="1000"/>
  </environment>
  <part name="plate" material="black">
    <rectangle size="1 1" divisions="8 8"/>
  </part>
  <part name="blocker" material="black" temperature="100"
        translate="0.25 0 0.43301270189221935">
    <rectangle size="0.25 0.25" divisions="1 1"/>
  </part>
</scene>
