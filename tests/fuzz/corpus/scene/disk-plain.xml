<?xml version="1.0"?>
<!-- a disk of radius 1 m resolved by the edge length alone (tests/cli/scene_options.py) -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="disk" material="black"><disk radius="1.0"/></part>
</scene>
