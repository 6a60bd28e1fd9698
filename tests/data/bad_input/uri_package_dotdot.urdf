<robot name="uri_package_dotdot">
  <link name="a">
    <visual>
      <geometry>
        <mesh filename="package://p/../../secret.stl"/>
      </geometry>
    </visual>
  </link>
</robot>
