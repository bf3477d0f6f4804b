<?xml version="1.0" encoding="UTF-8"?>
<!-- Which lane may go where (netedit: Connection mode). Main road: right lane straight or right turn,
     left lane straight or left turn. Side road: its one lane turns left or right. -->
<connections>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0"/>
    <connection from="W2C" to="C2E" fromLane="1" toLane="1"/>
    <connection from="W2C" to="C2S" fromLane="0" toLane="0"/>
    <connection from="E2C" to="C2W" fromLane="0" toLane="0"/>
    <connection from="E2C" to="C2W" fromLane="1" toLane="1"/>
    <connection from="E2C" to="C2S" fromLane="1" toLane="0"/>
    <connection from="S2C" to="C2W" fromLane="0" toLane="0"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0"/>
</connections>
