<?xml version="1.0" encoding="UTF-8"?>
<!--
  The seed paper's Monte Carlo study (its Table "Assumptions used to generate
  input parameter values for Monte Carlo simulation") on our finite-element
  Cassini model, thermal mode.  Paper result: a_z = (3.01 +- 0.33)e-9 m/s^2
  (2 sigma), mean 3.01e-9, sigma 1.63e-10, from 1e5 samples.

  k_d,umbr ~ N(0.6, 0.1): the paper's normal is not truncated; a draw with
  k_d + k_s > 1 (negative emissivity, probability ~0.3 %) or k_d < 0 is
  unphysical and redrawn (invalid="reject"), never clamped.
  The quadratic surrogate (docs/theory.md S1) makes 1e5 samples affordable on
  the full model; check-samples exact samples measure its error.
-->
<study scene="../../geometry/cassini.xml" mode="thermal" samples="100000" seed="2002"
       invalid="reject" surrogate="quadratic" check-samples="20">
  <parameter name="kd_umbr" target="material:kapton-umbrella-inner/diffuse"
             distribution="normal" mean="0.6" sigma="0.1"/>
  <parameter name="ks_umbr" target="material:kapton-umbrella-inner/specular"
             distribution="uniform" min="0" max="0.2"/>
  <parameter name="kd_ant" target="material:antenna-back/diffuse"
             distribution="uniform" min="0" max="0.6"/>
  <parameter name="ks_ant" target="material:antenna-back/specular"
             distribution="uniform" min="0" max="0.2"/>
  <parameter name="W_top" target="part:bus-top/power" distribution="uniform" min="0" max="94.4"/>
  <parameter name="W_bottom" target="part:bottom-wall/power" distribution="uniform" min="0"
             max="242"/>
  <output name="acceleration_z_m_s2"/>
  <output name="acceleration_x_m_s2"/>
  <output name="acceleration_y_m_s2"/>
</study>
