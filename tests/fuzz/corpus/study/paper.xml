<study mode="paper" samples="4">
  <parameter target="paper:kd1" distribution="uniform" min="0" max="1"/>
  <parameter target="paper:W_top" distribution="normal" mean="50" sigma="5" min="0"/>
</study>
