<?xml version="1.0"?>
<!-- validation/thermal: an emitter (1 m x 1 m, 100 W, black) under a
     1.4 m x 1.4 m cover 0.3 m above it whose front (inner, Kapton,
     diffuse k_d = KD, no specular part) faces the emitter and whose back
     (outer, gold) faces space; COVER and BLANKET are replaced by
     validate.py (sides, <blanket>). -->
<scene>
  <material name="black" emissivity="0.9" conductivity="20" thickness="0.002"/>
  <material name="kapton" diffuse="KD" specular="0"/>
  <material name="gold" diffuse="0.95" specular="0"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="0"/>
  <part name="emitter" material="black" power="100">
    <rectangle size="1 1" divisions="3 3"/>
  </part>
  <part name="cover" material="kapton" back-material="gold" COVER rotate="1 0 0 180"
        translate="0 0 0.3">
    <rectangle size="1.4 1.4" divisions="4 4"/>BLANKET
  </part>
</scene>
