<!-- expect: 5: duplicate part name 'p' (first at line 4) -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
