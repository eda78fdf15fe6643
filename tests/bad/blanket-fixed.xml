<!-- expect: 6: is a blanket and has a fixed temperature -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m" power="10" temperature="300"><rectangle size="1 1"/>
    <blanket inner="back" epsilon-star="0.03"/></part>
</scene>
