<?xml version="1.0"?>
<!-- validation/thermal: a sphere (r = 0.5 m, eps = 0.8) with internal power
     P = 100 W in deep space (sink 2.7 K).  Reference: every facet at
     T = ((P / A + eps sigma T_s^4) / (eps sigma))^(1/4), A = 4 pi r^2 (the
     tessellated area is smaller: the error falls as h^2); force zero to its
     standard error.  validate.py refines segments/divisions. -->
<scene>
  <material name="grey" diffuse="0.2" specular="0"/>
  <spacecraft mass="1"/>
  <part name="ball" material="grey" power="100">
    <sphere radius="0.5" segments="24" divisions="12"/>
  </part>
</scene>
