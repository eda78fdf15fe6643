<materials>
  <material name="x" diffuse="0.5"/>
  <material name="m" diffuse="0.5" specular="-0.1"/>
</materials>
