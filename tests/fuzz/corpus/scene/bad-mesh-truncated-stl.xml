<!-- expect: truncated.stl:0: -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><mesh file="data/truncated.stl"/></part>
</scene>
