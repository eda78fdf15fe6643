<!-- expect: 6: a second <spacecraft> (the first is at line 4) -->
<scene>
  <material name="black" emissivity="1"/>
  <spacecraft mass="1"/>
  <part name="plate" material="black"><rectangle size="1 1"/></part>
  <spacecraft mass="2"/>
</scene>
