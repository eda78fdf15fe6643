<!-- expect: 7: but no face that radiates -->
<scene>
  <material name="black" emissivity="1"/>
  <spacecraft mass="1"/>
  <part name="big" material="black" power="10"><rectangle size="1 1"/></part>
  <!-- a 1e-200 m square: its facets' areas underflow to 0 -->
  <part name="flat" material="black" power="100" translate="0 0 1">
    <rectangle size="1e-200 1e-200"/></part>
</scene>
