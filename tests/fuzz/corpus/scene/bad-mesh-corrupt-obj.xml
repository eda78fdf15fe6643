<!-- expect: corrupt.obj:3: -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><mesh file="data/corrupt.obj"/></part>
</scene>
