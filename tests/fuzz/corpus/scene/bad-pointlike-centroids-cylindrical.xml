<!-- expect: 6: cylindrical sources cannot be placed at facet centroids -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <pointlike>
    <sources type="cylindrical" part="p" power="10" at="facet-centroids"/>
  </pointlike>
</scene>
