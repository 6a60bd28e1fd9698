<robot name="written_under_a_german_locale">
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="revolute">
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1,5" upper="1,5" effort="10" velocity="1"/>
  </joint>
</robot>
