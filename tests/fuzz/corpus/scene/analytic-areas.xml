<?xml version="1.0"?>
<!-- Parts whose tessellated area is exact at any resolution (flat faces),
     used by tests/cli/mesh_json.py with the formulas written there. -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="plate" material="m" rotate="1 0 0 90" translate="0 0 1">
    <rectangle size="1.0 0.6" divisions="10 6"/>
  </part>
  <part name="box" material="m" translate="3 0 0">
    <box size="0.5 0.7 1.1" max-edge="0.2"/>
  </part>
  <part name="prism" material="m" translate="-3 0 0">
    <prism sides="12" radius="1.0" length="1.5" caps="both"/>
  </part>
  <part name="triangle" material="m">
    <polygon points="0 0 5  2 0 5  0 1 5"/>
  </part>
  <part name="lshape" material="m" sides="front">
    <polygon points="0 0 7  2 0 7  2 1 7  1 1 7  1 2 7  0 2 7"/>
  </part>
</scene>
