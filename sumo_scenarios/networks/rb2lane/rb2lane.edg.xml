<?xml version="1.0" encoding="UTF-8"?>
<edges version="1.20">
    <edge id="ring0" from="r0" to="r1" priority="3" numLanes="2" speed="11.11" shape="31.51,5.56 29.00,13.52 24.51,20.57 18.35,26.21 10.94,30.07 0.00,32.00"/>
    <edge id="in0" from="o0" to="r0" priority="2" numLanes="2" speed="13.89"/>
    <edge id="out0" from="r0" to="o0" priority="2" numLanes="2" speed="13.89"/>
    <edge id="ring1" from="r1" to="r2" priority="3" numLanes="2" speed="11.11" shape="0.00,32.00 -8.28,30.91 -16.00,27.71 -22.63,22.63 -27.71,16.00 -31.51,5.56"/>
    <edge id="in1" from="o1" to="r1" priority="2" numLanes="2" speed="13.89"/>
    <edge id="out1" from="r1" to="o1" priority="2" numLanes="2" speed="13.89"/>
    <edge id="ring2" from="r2" to="r3" priority="3" numLanes="2" speed="11.11" shape="-31.51,5.56 -31.88,-2.79 -30.07,-10.94 -26.21,-18.35 -20.57,-24.51 -13.52,-29.00 -5.56,-31.51"/>
    <edge id="in2" from="o2" to="r2" priority="2" numLanes="2" speed="13.89"/>
    <edge id="out2" from="r2" to="o2" priority="2" numLanes="2" speed="13.89"/>
    <edge id="ring3" from="r3" to="r0" priority="3" numLanes="2" speed="11.11" shape="-5.56,-31.51 2.79,-31.88 10.94,-30.07 18.35,-26.21 24.51,-20.57 29.00,-13.52 31.51,-5.56 31.51,5.56"/>
    <edge id="in3" from="o3" to="r3" priority="2" numLanes="2" speed="13.89"/>
    <edge id="out3" from="r3" to="o3" priority="2" numLanes="2" speed="13.89"/>
    <roundabout nodes="r0 r1 r2 r3" edges="ring0 ring1 ring2 ring3"/>
</edges>
