<!-- expect: empty.obj:0: no facets in mesh file -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><mesh file="data/empty.obj"/></part>
</scene>
