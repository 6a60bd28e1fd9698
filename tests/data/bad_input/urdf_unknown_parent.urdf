<robot name="unknown_parent">
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
  <joint name="j2" type="fixed">
    <parent link="no_such_link"/>
    <child link="a"/>
  </joint>
</robot>
