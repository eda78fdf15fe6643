<!-- expect: 6: both its sides must radiate -->
<scene>
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m" power="10" sides="front"><rectangle size="1 1"/>
    <blanket inner="back" epsilon-star="0.03"/></part>
</scene>
