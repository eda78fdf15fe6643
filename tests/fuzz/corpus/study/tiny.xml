<study mode="emission" scene="scene.xml" samples="16" seed="7" invalid="reject">
  <parameter name="kd" target="material:shiny/diffuse" distribution="normal" mean="0.3"
             sigma="0.05" min="0" max="0.6"/>
  <parameter target="material:black/specular" distribution="uniform" min="0" max="0.05"/>
  <parameter target="part:emitter/power" distribution="lognormal" mean="100" sigma="10"/>
  <parameter target="part:tri/temperature" distribution="triangular" min="250" mode="300"
             max="320"/>
  <correlation a="1" b="3" rho="0.3"/>
  <correlation a="2" b="4" rho="-0.2"/>
  <output name="acceleration_z_m_s2"/>
  <output name="temperature_K:tank"/>
</study>
