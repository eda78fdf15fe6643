<?xml version="1.0"?>
<!-- validation/viewfactors: concentric spheres r1 = 0.4 m, r2 = 1 m: from the
     outer sphere's inside face to itself F22 = 1 - A1/A2 (= 1 - (r1/r2)^2 for
     true spheres; the tessellated areas are used). -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="inner" material="black"><sphere radius="0.4" segments="48" divisions="24"/></part>
  <part name="outer" material="black" sides="back"><sphere radius="1" segments="96" divisions="48"/></part>
</scene>
