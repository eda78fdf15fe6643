<!-- expect: truncated-ascii.stl:9: -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><mesh file="data/truncated-ascii.stl"/></part>
</scene>
