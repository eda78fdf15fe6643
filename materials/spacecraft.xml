<?xml version="1.0" encoding="UTF-8"?>
<!--
  recoil material library: spacecraft thermal-control surfaces.

  Infrared optics of an opaque grey surface: emissivity = IR absorptance =
  1 - diffuse - specular (docs/theory.md, Eq. 1).  `solar-absorptance` is the
  solar (visible) absorptance alpha.  Emissivity and alpha are catalogue
  values; the split of the IR reflectance 1 - emissivity into a diffuse and a
  specular part is not tabulated in the sources and is an ASSUMPTION stated
  for each entry (films and metals: mostly specular; paints: diffuse).
  `phong` is the specular lobe exponent (1e6 = mirror; 3 = the seed paper's
  value for unpolished black Kapton).

  Sources:
  [F] Fortescue, Swinerd & Stark, Spacecraft Systems Engineering, 4th ed.,
      Wiley 2011, Table 11.3 (alpha / epsilon).
  [B] Bertolami, Francisco, Gil & Paramos, "Modeling the nongravitational
      acceleration during Cassini's gravitation experiments" (the seed paper,
      ../shared/reference), section IV.A: black Kapton MLI of the RTG shades.
-->
<materials>
  <!-- [B]: absorbance about 0.9 (taken as solar alpha), emittance about 0.8;
       phong 3 for the umbrella interior [B].  IR reflectance 0.2 split
       0.1 diffuse / 0.1 specular: ASSUMPTION ([B] uses k_s about 0.1). -->
  <material name="black-kapton" emissivity="0.80" specular="0.10" phong="3"
            solar-absorptance="0.90"/>

  <!-- [F]: aluminized Kapton, Kapton outside: alpha 0.40, epsilon 0.63.
       Reflectance 0.37 taken as 0.30 specular (glossy film) + 0.07 diffuse:
       ASSUMPTION. -->
  <material name="aluminized-kapton" emissivity="0.63" specular="0.30" phong="100"
            solar-absorptance="0.40"/>

  <!-- [F]: goldized Kapton: alpha 0.25, epsilon 0.02.  Reflectance 0.98 taken
       as 0.90 specular + 0.08 diffuse: ASSUMPTION. -->
  <material name="goldized-kapton" emissivity="0.02" specular="0.90" phong="100"
            solar-absorptance="0.25"/>

  <!-- [F]: epoxy black paint: alpha 0.95, epsilon 0.85; paints reflect
       diffusely (specular 0: ASSUMPTION). -->
  <material name="epoxy-black-paint" emissivity="0.85" specular="0" solar-absorptance="0.95"/>

  <!-- [F]: polyurethane black paint: alpha 0.95, epsilon 0.90; diffuse
       (ASSUMPTION). -->
  <material name="polyurethane-black-paint" emissivity="0.90" specular="0"
            solar-absorptance="0.95"/>

  <!-- [F]: silicone white paint: alpha 0.26, epsilon 0.83; diffuse
       (ASSUMPTION). -->
  <material name="silicone-white-paint" emissivity="0.83" specular="0"
            solar-absorptance="0.26"/>

  <!-- [F]: optical solar reflector (second-surface mirror): alpha 0.07,
       epsilon 0.74; the reflectance 0.26 is specular (ASSUMPTION: mirror). -->
  <material name="osr" emissivity="0.74" specular="0.26" phong="1e6" solar-absorptance="0.07"/>

  <!-- [F]: polished aluminium: alpha 0.24, epsilon 0.08; reflectance 0.92
       specular (ASSUMPTION: mirror-like, phong 1000).  Thermal properties of
       6061-T6 (conductivity 167 W/(m K), density 2700 kg/m^3, specific heat
       896 J/(kg K)): ASM handbook values quoted by MatWeb, ASSUMPTION for the
       alloy. -->
  <material name="polished-aluminium" emissivity="0.08" specular="0.92" phong="1000"
            solar-absorptance="0.24" conductivity="167" density="2700" specific-heat="896"/>

  <!-- GPHS-RTG fin coating: a high-emittance radiator coating.  No value is
       given in the project's sources; epsilon 0.90, diffuse remainder and
       alpha 0.90 are ASSUMPTIONS typical of black radiator coatings
       (compare [F] polyurethane black 0.95/0.90). -->
  <material name="gphs-rtg-fin" emissivity="0.90" specular="0" solar-absorptance="0.90"/>

  <!-- Solar cell (cover-glassed silicon): alpha 0.80, epsilon 0.82,
       reflectance 0.18 taken as 0.12 specular (cover glass) + 0.06 diffuse.
       All ASSUMPTIONS: typical values, not from the project's sources. -->
  <material name="solar-cell" emissivity="0.82" specular="0.12" phong="1000"
            solar-absorptance="0.80"/>
</materials>
