<!-- expect: 4: mesh file '.' is a directory -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><mesh file="."/></part>
</scene>
