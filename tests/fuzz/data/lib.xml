<?xml version="1.0"?>
<!-- tests/fuzz: a material library for the scenes of fuzz_scene -->
<materials>
  <material name="black" emissivity="0.9" solar-absorptance="0.95"/>
  <material name="shiny" diffuse="0.3" specular="0.4" phong="8" conductivity="200"
            density="2700" specific-heat="900" thickness="0.001"/>
</materials>
