<!-- expect: 5: conductance="-2" on <conductor>: must be >= 0 -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part><part name="p2" material="m"><rectangle size="1 1"/></part>
  <conductor from="p" to="p2" conductance="-2"/>
</scene>
