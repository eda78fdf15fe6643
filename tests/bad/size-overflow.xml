<!-- expect: 4: part p: a facet area of the primitive overflows to inf m^2 -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><sphere radius="4e125" segments="8" divisions="4"/></part>
</scene>
