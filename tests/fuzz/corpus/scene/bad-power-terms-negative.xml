<!-- expect: 5: power of part 'g' is negative at t = 0: the terms sum to -2 W -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="g" material="m"><rectangle size="1 1"/>
    <power><term power="1" half-life="10"/><term power="-3" half-life="5"/></power>
  </part>
</scene>
