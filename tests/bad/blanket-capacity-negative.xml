<!-- expect: 6: areal-capacity="-5" on <blanket>: must be >= 0 -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m" power="10"><rectangle size="1 1"/>
    <blanket inner="back" epsilon-star="0.03" areal-capacity="-5"/></part>
</scene>
