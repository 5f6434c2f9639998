<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint>
</robot>
