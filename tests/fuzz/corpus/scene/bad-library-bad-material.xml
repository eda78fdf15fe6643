<!-- expect: bad-library.xml:3: specular="-0.1" on <material>: must be in [0, 1] -->
<scene>
  <materials file="data/bad-library.xml"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
