<!-- expect: 4: <cylinder> needs the attribute 'length' -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><cylinder radius="1"/></part>
</scene>
