<?xml version="1.0" encoding="UTF-8"?>
<!-- the ending lane (a_drop lane 0, b_drop lane 2) has no successor: a vehicle on it must change lanes on the 40-45 m drop edge or before;
     c_split lane 0 leads only to the right turn, lane 1 only straight on -->
<connections version="1.20">
    <connection from="a_approach" to="a_drop" fromLane="0" toLane="0"/>
    <connection from="a_approach" to="a_drop" fromLane="1" toLane="1"/>
    <connection from="a_drop" to="a_exit" fromLane="1" toLane="0"/>
    <delete from="a_drop" to="a_exit" fromLane="0" toLane="0"/>
    <connection from="b_approach" to="b_drop" fromLane="0" toLane="0"/>
    <connection from="b_approach" to="b_drop" fromLane="1" toLane="1"/>
    <connection from="b_approach" to="b_drop" fromLane="2" toLane="2"/>
    <connection from="b_drop" to="b_exit" fromLane="0" toLane="0"/>
    <connection from="b_drop" to="b_exit" fromLane="1" toLane="1"/>
    <delete from="b_drop" to="b_exit" fromLane="2" toLane="1"/>
    <connection from="c_approach" to="c_split" fromLane="0" toLane="0"/>
    <connection from="c_approach" to="c_split" fromLane="1" toLane="1"/>
    <connection from="c_split" to="c_right" fromLane="0" toLane="0"/>
    <connection from="c_split" to="c_straight" fromLane="1" toLane="0"/>
    <delete from="c_split" to="c_straight" fromLane="0" toLane="0"/>
    <delete from="c_split" to="c_right" fromLane="1" toLane="0"/>
</connections>
