<?xml version="1.0"?>
<!-- validation/force: an isothermal closed enclosure (unit cube, six walls of
     different diffuse and specular reflectances, fronts inward), each wall
     emitting eps sigma T^4 A with T = 300 K.  Reference: zero net force (nothing
     escapes), all emitted power absorbed, energy closure to 1e-9, and every
     radiosity equal to sigma T^4 (the last checked in tests/test_radiosity.c). -->
<scene>
  <material name="m1" diffuse="0.5" specular="0" phong="1e+06"/>
  <material name="m2" diffuse="0.2" specular="0.3" phong="10"/>
  <material name="m3" diffuse="0" specular="0.6" phong="10"/>
  <material name="m4" diffuse="0.7" specular="0.1" phong="1e+06"/>
  <material name="m5" diffuse="0.1" specular="0" phong="1e+06"/>
  <material name="m6" diffuse="0.3" specular="0.3" phong="1e+06"/>
  <spacecraft mass="1"/>
  <part name="bottom" material="m1" sides="front" power="229.6501639695"  translate="0 0 -0.5">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="top" material="m2" sides="front" power="229.6501639695" rotate="1 0 0 180" translate="0 0 0.5">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="xminus" material="m3" sides="front" power="183.72013117560002" rotate="0 1 0 90" translate="-0.5 0 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="xplus" material="m4" sides="front" power="91.860065587800023" rotate="0 1 0 -90" translate="0.5 0 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="yminus" material="m5" sides="front" power="413.37029514509999" rotate="1 0 0 -90" translate="0 -0.5 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
  <part name="yplus" material="m6" sides="front" power="183.72013117559999" rotate="1 0 0 90" translate="0 0.5 0">
    <rectangle size="1 1" divisions="6 6"/>
  </part>
</scene>
