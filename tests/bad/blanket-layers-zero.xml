<!-- expect: 6: layers="0": must be an integer >= 1 -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m" power="10"><rectangle size="1 1"/>
    <blanket inner="back" layers="0" layer-emissivity="0.05"/></part>
</scene>
