<!-- expect: 6: lambertian source 's1' needs a nonzero normal -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <pointlike>
    <source name="s1" type="lambertian" power="5" position="0 0 1" normal="0 0 0"/>
  </pointlike>
</scene>
