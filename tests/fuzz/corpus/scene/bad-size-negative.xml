<!-- expect: 5: length="-1" on <cylinder>: must be > 0, got -1 -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m">
    <cylinder radius="1" length="-1"/></part>
</scene>
