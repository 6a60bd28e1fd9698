<robot name="uri_percent_dots">
  <link name="a">
    <visual>
      <geometry>
        <mesh filename="meshes/%2e%2e/%2e%2e/secret.stl"/>
      </geometry>
    </visual>
  </link>
</robot>
