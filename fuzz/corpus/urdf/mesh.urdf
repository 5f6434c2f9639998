<robot name="r">
  <link name="a"/>
  <link name="b">
    <collision><geometry><mesh filename="b.stl"/></geometry></collision>
  </link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
