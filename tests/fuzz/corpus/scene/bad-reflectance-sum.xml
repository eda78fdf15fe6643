<!-- expect: 3: material 'm': diffuse 0.7 + specular 0.5 exceeds 1 -->
<scene>
  <material name="m" diffuse="0.7" specular="0.5"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
