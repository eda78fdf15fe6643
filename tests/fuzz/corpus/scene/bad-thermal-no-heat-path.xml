<!-- expect: 6: can lose no heat -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9"/>
  <part name="radiator" material="m" power="10"><rectangle size="1 1"/></part>
  <part name="electronics" material="m" sides="none" power="5" translate="0 0 1">
    <rectangle size="0.2 0.2"/>
  </part>
</scene>
