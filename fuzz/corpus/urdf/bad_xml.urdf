<robot name="r">
  <link name="a">
</robot>
