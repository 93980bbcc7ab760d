<?xml version="1.0"?>
<robot name="bad">
  <link name="base">
</robot>
