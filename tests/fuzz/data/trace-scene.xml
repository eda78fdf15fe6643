<?xml version="1.0"?>
<!-- tests/fuzz: the fixed scene of fuzz_trace (3 parts, 6 facets, 12 faces):
     a plate that sees nothing (first, so that the single-threaded trace of
     LLVMFuzzerInitialize starts with a face without entries, the case of
     the fix of rc_trace.c emit_face), then a black plate facing a partly
     specular one at 0.5 m.  Its saved factors are the seeds
     tests/fuzz/corpus/trace/plates*.bin (docs/user-guide.md, "Fuzzing"). -->
<scene>
  <material name="black" emissivity="1"/>
  <material name="shiny" diffuse="0.3" specular="0.5" phong="30"/>
  <spacecraft mass="1"/>
  <part name="outward" material="black" sides="front" rotate="1 0 0 180" translate="0 0 -1">
    <rectangle size="1 1" divisions="1 1"/>
  </part>
  <part name="emitter" material="black" sides="front" power="10">
    <rectangle size="1 1" divisions="1 1"/>
  </part>
  <part name="receiver" material="shiny" rotate="1 0 0 180" translate="0 0 0.5">
    <rectangle size="1 1" divisions="1 1"/>
  </part>
</scene>
