<!-- expect: 3: sides="fron" on <part>: expected front|back|both -->
<scene>
  <part name="p" material="m" sides="fron"><rectangle size="1 1"/></part>
  <material name="m" diffuse="0.1" specular="0.1"/>
</scene>
