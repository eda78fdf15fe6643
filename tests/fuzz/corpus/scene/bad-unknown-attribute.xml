<!-- expect: 4: unknown attribute 'radus' on <cylinder> -->
<scene>
  <material name="m" diffuse="0.1" specular="0.1"/>
  <part name="p" material="m"><cylinder radus="1" length="1"/></part>
</scene>
