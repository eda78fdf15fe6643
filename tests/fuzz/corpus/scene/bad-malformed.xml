<!-- expect: 4: Opening and ending tag mismatch -->
<scene>
  <material name="m" diffuse="0.1"/>
  <part name="p" material="m"><rectangle size="1 1"/></prt>
</scene>
