<!-- expect: 6: source 's1': power must be > 0 W, got 0 -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <pointlike>
    <source name="s1" type="isotropic" power="0" position="0 0 1"/>
  </pointlike>
</scene>
