<!-- expect: 6: power schedule of part 'q' is not increasing in time: 10 s after 20 s -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="q" material="m"><rectangle size="1 1"/>
    <power><point time="0" power="1"/><point time="20" power="2"/>
      <point time="10" power="3"/></power></part>
</scene>
