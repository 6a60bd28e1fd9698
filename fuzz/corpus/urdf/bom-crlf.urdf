<?xml version="1.0"?>
<robot name="r">
  <link name="base"><visual><geometry><mesh filename="package://r/base.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="l1"><collision><origin xyz="0 0 0.1" rpy="0 1.57 0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision></link>
  <link name="l2"><visual><geometry><sphere radius="0.05"/></geometry></visual></link>
  <link name="l3"/>
  <joint name="a1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <joint name="e1" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="0 0 2"/><limit lower="0" upper="0.5" velocity="0.2" effort="1"/></joint>
  <joint name="f" type="revolute"><parent link="l2"/><child link="l3"/><axis xyz="1 0 0"/><limit lower="0" upper="1" velocity="1" effort="1"/>
    <mimic joint="a1" multiplier="2" offset="0.1"/></joint>
</robot>
