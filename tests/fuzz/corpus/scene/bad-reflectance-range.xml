<!-- expect: 3: diffuse="1.2" on <material>: must be in [0, 1], got 1.2 -->
<scene>
  <material name="m" diffuse="1.2"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
