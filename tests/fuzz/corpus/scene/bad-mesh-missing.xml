<!-- expect: 4: mesh file 'nothere.obj' not found -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><mesh file="nothere.obj"/></part>
</scene>
