<?xml version="1.0"?>
<!-- validation/thermal: two parallel grey plates 1 m x 1 m, 0.1 m apart,
     closed at the sides by perfect mirrors (specular 1, fixed, not
     radiating), which makes them infinite plates by the image method:
     net exchange sigma (T1^4 - T2^4) / (1/eps1 + 1/eps2 - 1) per m^2 for
     any split of the reflection into diffuse and specular.  eps1 = 0.8
     (diffuse), eps2 = 0.5 (rho_d 0.3, rho_s 0.2).  Outer faces do not
     radiate.  'hot' held at 350 K, 'cold' at 200 K: the heat supplied to 'hot' is A sigma (T1^4 - T2^4) / (1/eps1 + 1/eps2 - 1). -->
<scene>
  <material name="p1" diffuse="0.2" specular="0"/>
  <material name="p2" diffuse="0.3" specular="0.2"/>
  <material name="mirror" diffuse="0" specular="1"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="0"/>
  <part name="hot" material="p1" sides="front" temperature="350">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="cold" material="p2" sides="front" temperature="200" rotate="1 0 0 180"
        translate="0 0 0.1">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="walls" material="mirror" sides="none" temperature="300">
    <rectangle size="0.1 1" rotate="0 1 0 90" translate="0.5 0 0.05"/>
    <rectangle size="0.1 1" rotate="0 1 0 90" translate="-0.5 0 0.05"/>
    <rectangle size="1 0.1" rotate="1 0 0 90" translate="0 0.5 0.05"/>
    <rectangle size="1 0.1" rotate="1 0 0 90" translate="0 -0.5 0.05"/>
  </part>
</scene>
