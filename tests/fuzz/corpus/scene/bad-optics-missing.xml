<!-- expect: 3: material 'm' needs its infrared optics -->
<scene>
  <material name="m" phong="3"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
</scene>
