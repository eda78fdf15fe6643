<?xml version="1.0"?>
<!-- tests/core/test_oom.c: a tiny emission study on oom.xml. -->
<study mode="emission" samples="4" seed="1" invalid="reject" scene="oom.xml">
  <parameter name="p" target="part:plate/power" distribution="uniform" min="5" max="15"/>
  <parameter name="kd" target="material:al/diffuse" distribution="uniform" min="0.05" max="0.2"/>
  <output name="acceleration_z_m_s2"/>
</study>
