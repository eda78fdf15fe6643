<!-- expect: 4: 1e-320 is out of range -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="plate" material="black" power="1e-320"><rectangle size="1 1"/></part>
</scene>
