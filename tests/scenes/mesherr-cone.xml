<?xml version="1.0"?>
<!-- tests/cli/mesh_error.py: the outside of an open cone (radius 0.5 m at
     z = 0, apex at z = 1 m) emitting 100 W uniformly (Lambertian).  Nothing
     reflects or shadows (a convex surface), so the exact force is
     F = -(2/3)(W/c) (base area / lateral area) e_z = -(2/3)(W/c) r / sqrt(r^2 + L^2) e_z;
     the inscribed facets err by O(h^2) (docs/theory.md, section 2). -->
<scene>
  <material name="black" emissivity="1"/>
  <spacecraft mass="2"/>
  <part name="cone" material="black" sides="front" power="100">
    <cone radius="0.5" top-radius="0" length="1" caps="none"/>
  </part>
</scene>
