<!-- expect: 5: -->
<scene>
  <material name="m" emissivity="0.9"/>
  <part name="g" material="m"><rectangle size="1 1"/>
    <power><term power="1"/></power>
  </part>
</scene>
