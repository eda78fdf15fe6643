<?xml version="1.0"?>
<!-- validation/force: a closed box emitting uniformly: zero force -->
<scene>
  <material name="grey" emissivity="0.8" specular="0.1"/>
  <spacecraft mass="1"/>
  <part name="box" material="grey" power="100">
    <box size="1 0.6 0.4" divisions="6"/>
  </part>
</scene>
