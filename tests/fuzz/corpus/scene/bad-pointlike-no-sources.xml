<!-- expect: 1: the scene has no pointlike sources -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="p" material="m"><rectangle size="1 1"/></part>
  <pointlike/>
</scene>
