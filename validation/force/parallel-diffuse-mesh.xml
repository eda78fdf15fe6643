<?xml version="1.0"?>
<!-- validation/force (mesh error at the default 0.1 m mesh): a black 1 m x 1 m plate (front +z, 100 W) facing a
     parallel coaxial 1 m x 1 m receiver at h = 0.5 m (diffuse: diffuse="1") whose
     front faces the emitter.  Reference: Gauss-Legendre quadrature of the
     exchanged momentum in validate.py. -->
<scene>
  <material name="black" emissivity="1"/>
  <material name="receiver" diffuse="1"/>
  <spacecraft mass="1"/>
  <part name="emitter" material="black" sides="front" power="100">
    <rectangle size="1 1"/>
  </part>
  <part name="receiver" material="receiver" sides="front" rotate="1 0 0 180" translate="0 0 0.5">
    <rectangle size="1 1"/>
  </part>
</scene>
