<!-- expect: 6: epsilon-star="1.5": must be in (0, 1] -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m" power="10"><rectangle size="1 1"/>
    <blanket inner="back" epsilon-star="1.5"/></part>
</scene>
