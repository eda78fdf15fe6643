<!-- expect: 1: the acceleration needs the spacecraft's mass -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="plate" material="m" power="5"><rectangle size="1 1"/></part>
</scene>
