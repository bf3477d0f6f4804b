<?xml version="1.0"?>
<net version="1.20">
    <edge id="e0" from="a" to="b">
        <lane id="e0_0" index="0" length="10" shape="0,0 10,0">
