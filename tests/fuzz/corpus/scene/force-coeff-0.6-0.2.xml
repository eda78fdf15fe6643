<?xml version="1.0"?>
<!-- validation/force: force-per-watt coefficients.  A black emitter (1 m
     square, 100 W, front +z) under a tilted receiver (k_d = 0.6, k_s = 0.2,
     phong 3) that reflects once (the emitter is black, the receiver flat),
     so the force is linear in k_d and k_s: the coefficients a + b k_d + c k_s
     computed at (0.4, 0.1) must predict the solve at (0.6, 0.2). -->
<scene>
  <material name="black" emissivity="1"/>
  <material name="receiver" diffuse="0.6" specular="0.2" phong="3"/>
  <spacecraft mass="1"/>
  <part name="emitter" material="black" sides="front" power="100">
    <rectangle size="1 1" divisions="8 8"/>
  </part>
  <part name="receiver" material="receiver" sides="front" rotate="1 0 0 160" translate="0 0.2 0.6">
    <rectangle size="1.2 1" divisions="8 8"/>
  </part>
</scene>
