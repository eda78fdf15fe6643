<?xml version="1.0"?>
<!-- validation/force: a sphere emitting uniformly: zero force -->
<scene>
  <material name="grey" emissivity="0.8" specular="0.1"/>
  <spacecraft mass="1"/>
  <part name="sphere" material="grey" power="100">
    <sphere radius="0.5" segments="32" divisions="16"/>
  </part>
</scene>
