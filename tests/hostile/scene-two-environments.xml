<!-- expect: 4: a second <environment> (the first is at line 3) -->
<scene>
  <environment sink-temperature="3"/>
  <environment sink-temperature="4"/>
  <material name="black" emissivity="1"/>
  <part name="plate" material="black"><rectangle size="1 1"/></part>
</scene>
