<?xml version="1.0"?>
<!-- tests/fuzz: the fixed scene of fuzz_study (targets resolve against it)
     and a seed of fuzz_scene, which reads its inputs as this file: library
     and mesh paths resolve against tests/fuzz/data. -->
<scene>
  <materials file="lib.xml"/>
  <material name="white" diffuse="0.8" specular="0.05"/>
  <mesh-size max-edge="0.5"/>
  <spacecraft mass="250" center-of-mass="0.1 -0.05 0.2" epoch="0"/>
  <environment sink-temperature="3"><sun direction="1 0 0" flux="1361"/></environment>
  <part name="emitter" material="black" sides="front" power="100">
    <rectangle size="1 1" divisions="2 2"/>
  </part>
  <part name="mirror" material="shiny" back-material="white" rotate="1 0 0 170"
        translate="0 0.1 0.7"><disk radius="0.5" segments="8" rings="1"/></part>
  <part name="tank" material="white" translate="2 0 0">
    <sphere radius="0.3" segments="8"/>
  </part>
  <part name="tet" material="white" translate="-2 0 0"><mesh file="tet.obj" scale="0.5"/></part>
  <part name="tri" material="black" temperature="300"><mesh file="tri.stl"/></part>
</scene>
