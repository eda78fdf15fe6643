<?xml version="1.0" encoding="UTF-8"?>
<!--
  Paper mode: the seed paper's own coefficient formulas (docs/theory.md P1-P7)
  sampled over its Table "Assumptions used to generate input parameter values
  for Monte Carlo simulation", 1e5 samples.  The paper reports mean 3.01e-9 and
  sigma 1.63e-10 m/s^2 for a_z.  kd1 + ks1 > 1 is redrawn (invalid="reject").
-->
<study mode="paper" samples="100000" seed="2002" invalid="reject">
  <parameter name="kd_umbr" target="paper:kd1" distribution="normal" mean="0.6" sigma="0.1"/>
  <parameter name="ks_umbr" target="paper:ks1" distribution="uniform" min="0" max="0.2"/>
  <parameter name="kd_ant" target="paper:kd5" distribution="uniform" min="0" max="0.6"/>
  <parameter name="ks_ant" target="paper:ks5" distribution="uniform" min="0" max="0.2"/>
  <parameter name="W_top" target="paper:W_top" distribution="uniform" min="0" max="94.4"/>
  <parameter name="W_bottom" target="paper:W_bottom" distribution="uniform" min="0" max="242"/>
  <output name="acceleration_z_m_s2"/>
</study>
