<?xml version="1.0"?>
<!-- validation/viewfactors: the inside of a sphere (r = 1 m) split into a polar
     cap (polar angle < 60 deg) and the rest: F_ij = A_j / A_total.
     The cap is the paraboloid-free way to cut a sphere: two part meshes are
     made from one UV sphere by the generator script in validate.py. -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="cap" material="black" sides="front"><mesh file="sphere-cap.obj"/></part>
  <part name="rest" material="black" sides="front"><mesh file="sphere-rest.obj"/></part>
</scene>
