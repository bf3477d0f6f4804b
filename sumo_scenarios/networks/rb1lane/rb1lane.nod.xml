<?xml version="1.0" encoding="UTF-8"?>
<nodes version="1.20">
    <node id="r0" x="18.00" y="0.00" type="priority"/>
    <node id="o0" x="318.00" y="0.00" type="dead_end"/>
    <node id="r1" x="-1.57" y="17.93" type="priority"/>
    <node id="o1" x="-27.72" y="316.79" type="dead_end"/>
    <node id="r2" x="-18.00" y="0.00" type="priority"/>
    <node id="o2" x="-318.00" y="0.00" type="dead_end"/>
    <node id="r3" x="-1.57" y="-17.93" type="priority"/>
    <node id="o3" x="-27.72" y="-316.79" type="dead_end"/>
</nodes>
