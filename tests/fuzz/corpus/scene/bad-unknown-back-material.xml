<!-- expect: 5: part 'p': unknown back-material 'gold' -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>

  <part name="p" material="m" back-material="gold"><rectangle size="1 1"/></part>
</scene>
