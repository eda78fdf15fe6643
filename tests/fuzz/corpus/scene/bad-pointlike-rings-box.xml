<!-- expect: 6: rings of sources need a cylinder or prism -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><box size="1 1 1"/></part>
  <pointlike>
    <sources type="lambertian" part="p" power="10" rings="2" per-ring="4"/>
  </pointlike>
</scene>
