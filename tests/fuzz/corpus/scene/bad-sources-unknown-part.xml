<!-- expect: 6: <sources> part="nope": no part of that name -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <pointlike>
    <sources type="lambertian" part="nope" power="5" at="facet-centroids"/>
  </pointlike>
</scene>
