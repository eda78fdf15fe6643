<!-- expect: 5: mode emission needs at least one part with power -->
<scene>
  <material name="m" emissivity="0.9"/>
  <spacecraft mass="10"/>
  <part name="plate" material="m"><rectangle size="1 1"/></part>
</scene>
