<!-- expect: 4: part 'p': unknown material 'steel' -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="steel"><rectangle size="1 1"/></part>
</scene>
