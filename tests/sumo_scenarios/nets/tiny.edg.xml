<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="e0" from="a" to="b" numLanes="2" speed="30"/>
    <edge id="e1" from="b" to="c" numLanes="3" speed="30">
        <lane index="0" allow="bicycle"/>
    </edge>
    <edge id="e2" from="c" to="d" numLanes="2" speed="30"/>
    <edge id="side" from="c" to="t" numLanes="1" speed="14"/>
    <edge id="bike" from="c" to="u" numLanes="1" speed="6" allow="bicycle"/>
    <edge id="iso" from="x" to="y" numLanes="1" speed="14"/>
</edges>
