<robot name="uri_absolute">
  <link name="a">
    <visual>
      <geometry>
        <mesh filename="/etc/hostname"/>
      </geometry>
    </visual>
  </link>
</robot>
