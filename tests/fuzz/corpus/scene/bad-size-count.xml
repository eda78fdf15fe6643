<!-- expect: 4: size="1" on <box>: expected 3 numbers, got 1 -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><box size="1"/></part>
</scene>
