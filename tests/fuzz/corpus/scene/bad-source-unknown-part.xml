<!-- expect: 6: <source> part="rtg9": no part of that name -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <pointlike>
    <source name="s" type="isotropic" power="5" position="0 0 1" part="rtg9"/>
  </pointlike>
</scene>
