<!-- expect: 4: unknown element <cylnder> in <part> -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><cylnder radius="1" length="1"/></part>
</scene>
