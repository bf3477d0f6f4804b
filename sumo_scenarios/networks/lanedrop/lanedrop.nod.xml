<?xml version="1.0" encoding="UTF-8"?>
<!-- two urban roads whose lane count drops: 2 -> 1 (the right lane ends) and 3 -> 2 (the left lane ends);
     a third whose right lane turns right only, 45 m before a T-junction -->
<nodes version="1.20">
    <node id="a0" x="0.00" y="0.00" type="dead_end"/>
    <node id="a1" x="320.00" y="0.00" type="priority"/>
    <node id="a2" x="365.00" y="0.00" type="priority"/>
    <node id="a3" x="700.00" y="0.00" type="dead_end"/>
    <node id="b0" x="0.00" y="300.00" type="dead_end"/>
    <node id="b1" x="320.00" y="300.00" type="priority"/>
    <node id="b2" x="360.00" y="300.00" type="priority"/>
    <node id="b3" x="700.00" y="300.00" type="dead_end"/>
    <node id="c0" x="0.00" y="600.00" type="dead_end"/>
    <node id="c1" x="320.00" y="600.00" type="priority"/>
    <node id="c2" x="365.00" y="600.00" type="priority"/>
    <node id="c3" x="700.00" y="600.00" type="dead_end"/>
    <node id="c4" x="365.00" y="400.00" type="dead_end"/>
</nodes>
