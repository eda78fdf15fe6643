<!-- expect: 6: cylindrical source 'c': from = to = (1 2 3), the line has no length -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <pointlike>
    <source name="c" type="cylindrical" power="5" from="1 2 3" to="1 2 3"/>
  </pointlike>
</scene>
