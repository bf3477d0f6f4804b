<?xml version="1.0" encoding="UTF-8"?>
<!-- one lane with a joint of 0.34 rad in its shape, 150 m from its start (as OSM ways have) -->
<edges>
    <edge id="AB" from="A" to="B" priority="1" numLanes="1" speed="13.89" shape="0.0,0.0 150.0,0.0 290.0,50.0"/>
</edges>
