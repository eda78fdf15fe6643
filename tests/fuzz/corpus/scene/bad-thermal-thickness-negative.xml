<!-- expect: 5: thickness="-0.002" on <part>: must be > 0 -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9" conductivity="200" density="2700" specific-heat="900"/>
  <part name="p" material="m" power="10" thickness="-0.002"><rectangle size="1 1"/></part>
</scene>
