<!-- expect: 6: no heat can leave the scene -->
<scene>
  <!-- a closed box, faces inward, with power: no steady state exists -->
  <spacecraft mass="1"/>
  <material name="m" emissivity="0.8"/>
  <part name="box" material="m" sides="back" power="10"><box size="1 1 1"/></part>
</scene>
