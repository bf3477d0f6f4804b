<?xml version="1.0" encoding="UTF-8"?>
<!-- Main road W-E: 2 lanes per direction, 50 km/h, priority 3. Side road from the south: 1 lane, priority 1. -->
<edges>
    <edge id="W2C" from="W" to="C" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C2W" from="C" to="W" numLanes="2" speed="13.89" priority="3"/>
    <edge id="E2C" from="E" to="C" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C2E" from="C" to="E" numLanes="2" speed="13.89" priority="3"/>
    <edge id="S2C" from="S" to="C" numLanes="1" speed="13.89" priority="1"/>
    <edge id="C2S" from="C" to="S" numLanes="1" speed="13.89" priority="1"/>
</edges>
