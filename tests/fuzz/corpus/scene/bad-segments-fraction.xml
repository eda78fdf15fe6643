<!-- expect: 4: segments="2.5" on <disk>: 2.5 is not an integer -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><disk radius="1" segments="2.5"/></part>
</scene>
