<!-- expect: 4: radius="1.0m" on <disk>: 'm' is not a number -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><disk radius="1.0m"/></part>
</scene>
