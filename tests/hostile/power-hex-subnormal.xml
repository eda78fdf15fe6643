<!-- expect: 4: '0x1p-1074' is not a number -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="plate" material="black" power="0x1p-1074"><rectangle size="1 1"/></part>
</scene>
