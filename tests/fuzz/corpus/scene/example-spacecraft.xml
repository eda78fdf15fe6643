<?xml version="1.0" encoding="UTF-8"?>
<!--
  recoil example: a first sketch of a deep-space probe, exercising most
  primitives.  Frame: z along the high-gain antenna axis (towards the Earth),
  origin at the base of the main bus.  Dimensions are illustrative, not a
  model of a real spacecraft (see geometry/cassini.xml for that).
-->
<scene>
  <materials file="../materials/spacecraft.xml"/>
  <!-- inline material: the same attributes as a library entry -->
  <material name="hga-white" emissivity="0.85" specular="0.05" phong="3" solar-absorptance="0.3"/>

  <spacecraft mass="2500" center-of-mass="0 0 0.6"/>
  <environment sink-temperature="2.7">
    <sun direction="0 0 1" flux="15"/>
  </environment>
  <mesh-size max-edge="0.15"/>

  <!-- dodecagonal main bus, closed (outward faces radiate) -->
  <part name="bus" material="black-kapton">
    <prism sides="12" radius="1.0" length="1.2" caps="both"/>
  </part>
  <!-- conical upper module between the bus and the antenna -->
  <part name="upper-module" material="black-kapton" translate="0 0 1.2">
    <cone radius="0.7" top-radius="0.45" length="0.5" caps="none"/>
  </part>
  <!-- the 4 m high-gain antenna: front (concave) side towards +z -->
  <part name="hga" material="hga-white" back-material="black-kapton" translate="0 0 1.7">
    <paraboloid diameter="4.0" focal-length="1.4"/>
  </part>
  <!-- cylindrical lower module under the bus, with its bottom wall -->
  <part name="lower-module" material="aluminized-kapton" translate="0 0 -0.9">
    <cylinder radius="0.55" length="0.9" caps="none"/>
  </part>
  <part name="bottom-wall" material="epoxy-black-paint" sides="front" power="50"
        rotate="1 0 0 180" translate="0 0 -0.9">
    <disk radius="0.55"/>
  </part>
  <!-- a probe on the side: a box with a heat-shield disk -->
  <part name="probe" material="goldized-kapton" translate="1.25 0 0.6">
    <box size="0.4 0.6 0.6"/>
  </part>
  <part name="probe-shield" material="silicone-white-paint" rotate="0 1 0 90" translate="1.46 0 0.6">
    <disk radius="0.3" inner-radius="0.05" segments="24" rings="3"/>
  </part>
  <!-- a magnetometer boom: a triangular polygon fin -->
  <part name="boom-fin" material="polished-aluminium">
    <polygon points="-1.0 0 0.2  -2.2 0 0.3  -1.0 0 0.5"/>
  </part>
  <!-- three RTGs (closed cylinders, 1.14 m long) at 0, 120 and 180 degrees,
       each with an eight-panel cover (an OBJ mesh) facing the bus -->
  <part name="rtg1" material="gphs-rtg-fin" power="4000" translate="1.2 0 -1.6">
    <cylinder radius="0.15" length="1.14" caps="both"/>
  </part>
  <part name="rtg2" material="gphs-rtg-fin" power="4000" rotate="0 0 1 120">
    <cylinder radius="0.15" length="1.14" caps="both" translate="1.2 0 -1.6"/>
  </part>
  <part name="rtg3" material="gphs-rtg-fin" power="4000" rotate="0 0 1 180">
    <cylinder radius="0.15" length="1.14" caps="both" translate="1.2 0 -1.6"/>
  </part>
  <part name="rtg1-cover" material="black-kapton" back-material="aluminized-kapton">
    <mesh file="rtg-cover.obj" rotate="0 0 1 90" translate="1.2 0 -1.68"/>
  </part>
  <part name="rtg2-cover" material="black-kapton" back-material="aluminized-kapton"
        rotate="0 0 1 120">
    <mesh file="rtg-cover.obj" rotate="0 0 1 90" translate="1.2 0 -1.68"/>
  </part>
  <part name="rtg3-cover" material="black-kapton" back-material="aluminized-kapton"
        rotate="0 0 1 180">
    <mesh file="rtg-cover.obj" rotate="0 0 1 90" translate="1.2 0 -1.68"/>
  </part>
  <!-- a propellant-line sphere -->
  <part name="tank" material="silicone-white-paint" translate="-0.6 0.6 -0.4">
    <sphere radius="0.25"/>
  </part>
</scene>
