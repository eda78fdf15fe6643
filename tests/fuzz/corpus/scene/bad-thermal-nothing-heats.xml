<!-- expect: 5: nothing supplies heat -->
<scene>
  <spacecraft mass="1"/>
  <environment sink-temperature="0"/>
  <part name="plate" material="m"><rectangle size="1 1"/></part>
  <material name="m" emissivity="0.9"/>
</scene>
