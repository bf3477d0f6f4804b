<?xml version="1.0" encoding="UTF-8"?>
<edges version="1.20">
    <edge id="ring0" from="r0" to="r1" priority="3" numLanes="1" speed="8.33" shape="18.00,0.00 17.39,4.66 15.59,9.00 12.73,12.73 9.00,15.59 4.66,17.39 -1.57,17.93"/>
    <edge id="in0" from="o0" to="r0" priority="2" numLanes="1" speed="13.89"/>
    <edge id="out0" from="r0" to="o0" priority="2" numLanes="1" speed="13.89"/>
    <edge id="ring1" from="r1" to="r2" priority="3" numLanes="1" speed="8.33" shape="-1.57,17.93 -6.16,16.91 -10.32,14.74 -13.79,11.57 -16.31,7.61 -17.73,3.13 -18.00,0.00"/>
    <edge id="in1" from="o1" to="r1" priority="2" numLanes="1" speed="13.89"/>
    <edge id="out1" from="r1" to="o1" priority="2" numLanes="1" speed="13.89"/>
    <edge id="ring2" from="r2" to="r3" priority="3" numLanes="1" speed="8.33" shape="-18.00,0.00 -17.39,-4.66 -15.59,-9.00 -12.73,-12.73 -9.00,-15.59 -4.66,-17.39 -1.57,-17.93"/>
    <edge id="in2" from="o2" to="r2" priority="2" numLanes="1" speed="13.89"/>
    <edge id="out2" from="r2" to="o2" priority="2" numLanes="1" speed="13.89"/>
    <edge id="ring3" from="r3" to="r0" priority="3" numLanes="1" speed="8.33" shape="-1.57,-17.93 3.13,-17.73 7.61,-16.31 11.57,-13.79 14.74,-10.32 16.91,-6.16 18.00,-0.00"/>
    <edge id="in3" from="o3" to="r3" priority="2" numLanes="1" speed="13.89"/>
    <edge id="out3" from="r3" to="o3" priority="2" numLanes="1" speed="13.89"/>
    <roundabout nodes="r0 r1 r2 r3" edges="ring0 ring1 ring2 ring3"/>
</edges>
