<!-- expect: 4: <prism> sides="2": expected an integer >= 3 -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><prism sides="2" radius="1" length="1"/></part>
</scene>
