<!-- expect: 5: no face of the scene radiates -->
<scene>
  <material name="m" emissivity="0.9"/>
  <spacecraft mass="10"/>
  <part name="shield" material="m" sides="none" power="10"><rectangle size="1 1"/></part>
</scene>
