<?xml version="1.0" encoding="UTF-8"?>
<edges version="1.20">
    <edge id="main0" from="m0" to="m1" type="highway.motorway" priority="13" numLanes="2" speed="33.33"/>
    <edge id="acc1" from="m1" to="m2" type="highway.motorway" priority="13" numLanes="3" speed="33.33"/>
    <edge id="main1" from="m2" to="m3" type="highway.motorway" priority="13" numLanes="2" speed="33.33"/>
    <edge id="acc2" from="m3" to="m4" type="highway.motorway" priority="13" numLanes="3" speed="33.33"/>
    <edge id="main2" from="m4" to="m5" type="highway.motorway" priority="13" numLanes="2" speed="33.33"/>
    <edge id="ramp1" from="a0" to="m1" type="highway.motorway_link" priority="9" numLanes="1" speed="22.22" shape="300.00,-90.00 600.00,-20.00 700.00,-5.00"/>
    <edge id="ramp2" from="b0" to="m3" type="highway.motorway_link" priority="9" numLanes="1" speed="22.22" shape="1100.00,-80.00 1400.00,-18.00 1500.00,-5.00"/>
</edges>
