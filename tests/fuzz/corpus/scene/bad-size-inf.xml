<!-- expect: 4: radius="inf" on <disk>: inf is not a finite number -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><disk radius="inf"/></part>
</scene>
