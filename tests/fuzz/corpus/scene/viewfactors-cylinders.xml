<?xml version="1.0"?>
<!-- validation/viewfactors: two long parallel cylinders r = 0.1 m, centres
     D = 0.3 m apart (crossed strings: F = (1/pi)(sqrt(X^2-1) + asin(1/X) - X),
     X = D/(2r)). The emitter is the middle 0.6 m of cylinder 1; cylinder 2 is
     12 m long so that its ends matter below 0.1 %. -->
<scene>
  <material name="black" emissivity="1"/>
  <part name="c1" material="black" sides="front" translate="0 0 -0.3">
    <cylinder radius="0.1" length="0.6" segments="64" divisions="6"/></part>
  <part name="c1-ends" material="black" sides="none">
    <cylinder radius="0.1" length="5.7" segments="64" divisions="4" translate="0 0 -6"/>
    <cylinder radius="0.1" length="5.7" segments="64" divisions="4" translate="0 0 0.3"/>
  </part>
  <part name="c2" material="black" sides="front" translate="0.3 0 -6">
    <cylinder radius="0.1" length="12" segments="64" divisions="60"/></part>
</scene>
