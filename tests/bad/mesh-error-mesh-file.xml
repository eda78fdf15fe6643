<!-- expect: 10: mesh-error: part cover is a mesh file and cannot be coarsened -->
<scene>
  <!-- solve with the mesh error on a part read from a mesh file: it cannot be coarsened -->
  <material name="m" emissivity="0.9"/>
  <spacecraft mass="10"/>
  <part name="plate" material="m" power="10">
    <rectangle size="1 1"/>
  </part>
  <part name="cover" material="m" power="5">
    <mesh file="../../geometry/rtg-cover.obj"/>
  </part>
</scene>
