<!-- expect: 5: specific-heat="-900" on <material>: must be > 0 -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9" conductivity="200" density="2700" specific-heat="-900"
            thickness="0.001"/>
  <part name="p" material="m" power="10"><rectangle size="1 1"/></part>
</scene>
