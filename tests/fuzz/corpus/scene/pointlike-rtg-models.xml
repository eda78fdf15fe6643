<?xml version="1.0" encoding="UTF-8"?>
<!--
  validation/pointlike: the paper's RTG sensitivity (section III.C) on an
  ASSUMED geometry.  A GPHS-RTG as a closed cylinder, radius 0.21 m, 1.14 m
  long (data.md), along +x from x = 0.08 m, under the project's eight-panel
  cover (geometry/rtg-cover.obj: half of a 16-gon, circumradius 0.35 m,
  1.3 m long, fronts towards the axis), rotated so that the cover lies on the
  +z side of the RTG as the paper's umbrella does (rotate 1 1 1 120 maps
  x -> y -> z -> x).  The cover's inner face reflects as the paper's
  scenario 2 (k_d = 0.4, k_s = 0.1, shininess 3).  Three models of the same
  RTG, each of 1000 W (each entry is computed on its own; the net force of
  this file, the sum of the three, means nothing):
    iso4  four isotropic sources on the centre line,
    cyl   one cylindrical (line) source along the axis,
    lamb24  24 Lambertian sources, four rings of six, on the lateral surface.
-->
<scene>
  <material name="rtg-fin" emissivity="0.9"/>
  <material name="cover-inner" diffuse="0.4" specular="0.1" phong="3"/>
  <material name="cover-outer" emissivity="0.63"/>
  <spacecraft mass="4591"/>
  <part name="rtg" material="rtg-fin" rotate="1 1 1 120">
    <cylinder radius="0.21" length="1.14" caps="both" segments="24" divisions="6" rings="2"
              translate="0 0 0.08"/>
  </part>
  <part name="cover" material="cover-inner" back-material="cover-outer">
    <mesh file="../../geometry/rtg-cover.obj" rotate="1 1 1 120"/>
  </part>
  <pointlike>
    <sources name="iso4" type="isotropic" part="rtg" power="1000" rings="4"/>
    <sources name="cyl" type="cylindrical" part="rtg" power="1000"/>
    <sources name="lamb24" type="lambertian" part="rtg" power="1000" rings="4" per-ring="6"/>
  </pointlike>
</scene>
