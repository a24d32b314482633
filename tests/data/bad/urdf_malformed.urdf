<?xml version="1.0"?>
<robot name="bad">
  <link name="base_link">
    <visual>
  </link>
</robot>
