<?xml version="1.0"?>
<!-- validation/thermal: a 1 m x 1 m plate in sunlight (1361 W/m^2 at 30
     degrees from its front normal), front eps1 = 0.8 (rho_d = rho_s = 0.1,
     solar absorptance 0.6), back eps2 = 0.3, sink 0 K.  References:
     T = (alpha S cos th / ((eps1 + eps2) sigma))^(1/4), recoil
     -(2/3)(sigma A / c)(eps1 - eps2) T^4 n, solar pressure
     -(S A cos th / c)[(alpha + rho_d)s + 2(rho_s cos th + rho_d / 3) n]
     with rho_d, rho_s the solar reflectances (1 - alpha) split like the IR
     ones (data.md; rc_thermal.h, (Eq. H4)). -->
<scene>
  <material name="front" diffuse="0.1" specular="0.1" solar-absorptance="0.6"/>
  <material name="back" emissivity="0.3" specular="0"/>
  <spacecraft mass="1"/>
  <environment sink-temperature="0">
    <sun direction="0 0.5 0.86602540378443865" flux="1361"/>
  </environment>
  <part name="plate" material="front" back-material="back" sides="both">
    <rectangle size="1 1" divisions="4 4"/>
  </part>
</scene>
