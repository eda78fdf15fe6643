<!-- expect: 5: <conductor> to="bus": no part of that name -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <conductor from="p" to="bus" conductance="1"/>
</scene>
