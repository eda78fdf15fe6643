<!-- expect: 3: power="-5" on <part>: must be >= 0, got -5 -->
<scene>
  <part name="p" material="m" power="-5"><rectangle size="1 1"/></part>
  <material name="m" diffuse="0.1" specular="0.1"/>
</scene>
