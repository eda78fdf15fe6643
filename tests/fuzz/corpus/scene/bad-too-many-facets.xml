<!-- expect: 5: more than the limit of 10000000 -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m">
    <cylinder radius="1" length="1" segments="100000" divisions="100000"/>
  </part>
</scene>
