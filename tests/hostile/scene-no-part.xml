<!-- expect: 2: the scene has no <part> -->
<scene>
  <material name="black" emissivity="1"/>
  <spacecraft mass="1"/>
</scene>
