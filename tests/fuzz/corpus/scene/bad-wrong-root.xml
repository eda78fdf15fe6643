<!-- expect: 2: root element is <materials>, expected <scene> -->
<materials>
  <material name="m" diffuse="0.1" specular="0.1"/>
</materials>
