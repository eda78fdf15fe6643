<?xml version="1.0"?>
<!-- tests/cli/mesh_error.py: an isolated sphere of radius 0.5 m dissipating
     100 W (thermal mode).  Its mean temperature follows from the area alone,
     eps sigma A (T^4 - T_sink^4) = P, with the exact A = 4 pi r^2; the
     inscribed facets' area errs by O(h^2) (docs/theory.md, section 2). -->
<scene>
  <material name="grey" emissivity="0.8"/>
  <part name="sphere" material="grey" power="100">
    <sphere radius="0.5"/>
  </part>
</scene>
