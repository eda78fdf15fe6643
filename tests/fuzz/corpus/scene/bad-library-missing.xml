<!-- expect: 3: material library 'nope.xml' not found -->
<scene>
  <materials file="nope.xml"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
