<!-- expect: 6: blanket without areal-capacity -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9" density="100" specific-heat="1000" thickness="0.001"/>
  <part name="p" material="m" power="10"><rectangle size="1 1"/>
    <blanket inner="back" epsilon-star="0.03"/></part>
</scene>
