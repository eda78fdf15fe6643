<?xml version="1.0"?>
<!-- tests/fuzz: the fixed scene of fuzz_trace (2 parts, 4 facets, 8 faces):
     a black plate facing a partly specular one at 0.5 m; its saved factors
     are the seed tests/fuzz/corpus/trace/plates.bin (docs/user-guide.md,
     "Fuzzing"). -->
<scene>
  <material name="black" emissivity="1"/>
  <material name="shiny" diffuse="0.3" specular="0.5" phong="30"/>
  <spacecraft mass="1"/>
  <part name="emitter" material="black" sides="front" power="10">
    <rectangle size="1 1" divisions="1 1"/>
  </part>
  <part name="receiver" material="shiny" rotate="1 0 0 180" translate="0 0 0.5">
    <rectangle size="1 1" divisions="1 1"/>
  </part>
</scene>
