<!-- expect: 4: '0x1p0 1' is not a number -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="plate" material="black"><rectangle size="0x1p0 1"/></part>
</scene>
