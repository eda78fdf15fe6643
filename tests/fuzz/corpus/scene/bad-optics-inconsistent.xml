<!-- expect: 3: material 'm': diffuse 0.3 + specular 0.1 + emissivity 0.5 = 0.9, not 1 -->
<scene>
  <material name="m" diffuse="0.3" specular="0.1" emissivity="0.5"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
