<!-- expect: 4: power="inf" on <part>: inf is not a finite number -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="plate" material="m" power="inf"><rectangle size="1 1"/></part>
</scene>
