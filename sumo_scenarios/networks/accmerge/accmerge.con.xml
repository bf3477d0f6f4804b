<?xml version="1.0" encoding="UTF-8"?>
<!-- the ramp feeds the acceleration lane (lane 0) only; lane 0 ends where the main road narrows to two lanes -->
<connections version="1.20">
    <connection from="main0" to="acc1" fromLane="0" toLane="1"/>
    <connection from="main0" to="acc1" fromLane="1" toLane="2"/>
    <connection from="ramp1" to="acc1" fromLane="0" toLane="0"/>
    <connection from="acc1" to="main1" fromLane="1" toLane="0"/>
    <connection from="acc1" to="main1" fromLane="2" toLane="1"/>
    <delete from="acc1" to="main1" fromLane="0" toLane="0"/>
    <connection from="main1" to="acc2" fromLane="0" toLane="1"/>
    <connection from="main1" to="acc2" fromLane="1" toLane="2"/>
    <connection from="ramp2" to="acc2" fromLane="0" toLane="0"/>
    <connection from="acc2" to="main2" fromLane="1" toLane="0"/>
    <connection from="acc2" to="main2" fromLane="2" toLane="1"/>
    <delete from="acc2" to="main2" fromLane="0" toLane="0"/>
</connections>
