<?xml version="1.0"?>
<!-- validation/force: a long cylinder (lateral surface, outer face)
     emitting uniformly: zero force -->
<scene>
  <material name="grey" emissivity="0.9"/>
  <spacecraft mass="1"/>
  <part name="cylinder" material="grey" sides="front" power="100">
    <cylinder radius="0.1" length="4" segments="24" divisions="40"/>
  </part>
</scene>
