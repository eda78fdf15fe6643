<!-- expect: 4: radius="0" on <sphere>: must be > 0, got 0 -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><sphere radius="0"/></part>
</scene>
