<?xml version="1.0" encoding="UTF-8"?>
<nodes version="1.20">
    <node id="r0" x="31.51" y="5.56" type="priority"/>
    <node id="o0" x="326.96" y="57.65" type="dead_end"/>
    <node id="r1" x="0.00" y="32.00" type="priority"/>
    <node id="o1" x="0.00" y="332.00" type="dead_end"/>
    <node id="r2" x="-31.51" y="5.56" type="priority"/>
    <node id="o2" x="-326.96" y="57.65" type="dead_end"/>
    <node id="r3" x="-5.56" y="-31.51" type="priority"/>
    <node id="o3" x="-57.65" y="-326.96" type="dead_end"/>
</nodes>
