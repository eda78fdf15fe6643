<?xml version="1.0"?>
<!-- validation/thermal: an isolated cube (0.2 m, shell 2 mm of aluminium,
     eps = 0.85) cooling from 400 K into a 0 K sink.  Every facet has the same
     C/A and emission per area, so it stays isothermal:
     t = (rho c t_h / (3 eps sigma)) (T^-3 - T0^-3). -->
<scene>
  <material name="al" emissivity="0.85" specular="0" density="2700" specific-heat="900"
            thickness="0.002"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="0"/>
  <part name="cube" material="al">
    <box size="0.2 0.2 0.2"/>
  </part>
</scene>
