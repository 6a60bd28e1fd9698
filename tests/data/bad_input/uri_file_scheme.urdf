<robot name="uri_file_scheme">
  <link name="a">
    <visual>
      <geometry>
        <mesh filename="file:///etc/hostname"/>
      </geometry>
    </visual>
  </link>
</robot>
