<!-- expect: 4: size="1 nan" on <rectangle>: nan is not a finite number -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><rectangle size="1 nan"/></part>
</scene>
