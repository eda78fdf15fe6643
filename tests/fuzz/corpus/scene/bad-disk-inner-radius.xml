<!-- expect: 4: <disk>: inner-radius 2 must be below radius 1 -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><disk radius="1" inner-radius="2"/></part>
</scene>
