<?xml version="1.0"?>
<!-- validation/thermal: the same blanket built from explicit single sheets: inner layer,
     5 shields and outer layer, 0.02 m apart (each sheet one temperature).
     Hot plate (eps 0.9, 350 K) and cold plate (eps 0.9, 100 K), 1 m x 1 m,
     0.2 m apart, closed at the sides by perfect mirrors (the image method of
     parallel-fixed.xml: infinite plates).  Between them a blanket: inner
     layer eps_i = 0.8 (black Kapton, facing the hot plate), outer layer
     eps_o = 0.05 (gold), N = 5 shields of emissivity e = 0.05 inside:
     q = sigma (Th^4 - Tc^4) / (1/eps_h + 1/eps_i - 1 + 1/eps* + 1/eps_o + 1/eps_c - 1),
     eps* = 1 / ((N + 1)(2/e - 1)) (docs/theory.md (Eq. H18)). -->
<scene>
  <material name="hot" diffuse="0.1" specular="0"/>
  <material name="cold" diffuse="0.1" specular="0"/>
  <material name="kapton" diffuse="0.2" specular="0"/>
  <material name="gold" diffuse="0.95" specular="0"/>
  <material name="shield" diffuse="0.95" specular="0"/>
  <material name="mirror" diffuse="0" specular="1"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="0"/>
  <part name="hot" material="hot" sides="front" temperature="350">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="inner-layer" material="kapton" back-material="shield" rotate="1 0 0 180"
        translate="0 0 0.05">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="shield1" material="shield" back-material="shield" rotate="1 0 0 180"
        translate="0 0 0.07">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="shield2" material="shield" back-material="shield" rotate="1 0 0 180"
        translate="0 0 0.09">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="shield3" material="shield" back-material="shield" rotate="1 0 0 180"
        translate="0 0 0.11">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="shield4" material="shield" back-material="shield" rotate="1 0 0 180"
        translate="0 0 0.13">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="shield5" material="shield" back-material="shield" rotate="1 0 0 180"
        translate="0 0 0.15">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="outer-layer" material="shield" back-material="gold" rotate="1 0 0 180"
        translate="0 0 0.17">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="cold" material="cold" sides="front" temperature="100" rotate="1 0 0 180"
        translate="0 0 0.2">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="walls" material="mirror" sides="none" temperature="300">
    <rectangle size="0.2 1" rotate="0 1 0 90" translate="0.5 0 0.1"/>
    <rectangle size="0.2 1" rotate="0 1 0 90" translate="-0.5 0 0.1"/>
    <rectangle size="1 0.2" rotate="1 0 0 90" translate="0 0.5 0.1"/>
    <rectangle size="1 0.2" rotate="1 0 0 90" translate="0 -0.5 0.1"/>
  </part>
</scene>
