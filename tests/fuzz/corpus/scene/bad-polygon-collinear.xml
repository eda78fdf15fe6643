<!-- expect: 5: polygon -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m">
    <polygon points="0 0 0  1 0 0  2 0 0"/>
  </part>
</scene>
