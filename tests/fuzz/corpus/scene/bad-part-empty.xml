<!-- expect: 3: Expecting an element -->
<scene>
  <part name="p" material="m"></part>
  <material name="m" diffuse="0.1" specular="0.1"/>
</scene>
