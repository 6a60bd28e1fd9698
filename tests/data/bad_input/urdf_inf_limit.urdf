<robot name="inf_limit">
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-inf" upper="inf" effort="10" velocity="1"/>
  </joint>
</robot>
