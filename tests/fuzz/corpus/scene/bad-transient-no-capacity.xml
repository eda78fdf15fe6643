<!-- expect: 6: part 'panel' has zero heat capacity -->
<scene>
  <spacecraft mass="1"/>
  <material name="al" emissivity="0.9" conductivity="200" density="2700" specific-heat="900"/>
  <part name="bus" material="al" power="10" thickness="0.002"><box size="1 1 1"/></part>
  <part name="panel" material="al" translate="2 0 0"><rectangle size="1 1"/></part>
</scene>
