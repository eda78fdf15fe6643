<!-- expect: 4: rotate on <part>: the axis (0 0 0) has no direction -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m" rotate="0 0 0 90"><rectangle size="1 1"/></part>
</scene>
