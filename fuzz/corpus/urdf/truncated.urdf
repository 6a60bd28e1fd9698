<?xml version="1.0"?>
<robot name="r">
  <link name="base"><visual><geometry><mesh filename="package://r/base.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="l1"><collision><origin xyz="0 0 0.1" rpy="