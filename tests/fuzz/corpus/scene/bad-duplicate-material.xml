<!-- expect: 5: material 'm' is defined twice -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>

  <material name="m" emissivity="0.5"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
