<?xml version="1.0" encoding="UTF-8"?>
<edges version="1.20">
    <edge id="a_approach" from="a0" to="a1" type="highway.secondary" priority="10" numLanes="2" speed="13.89"/>
    <edge id="a_drop" from="a1" to="a2" type="highway.secondary" priority="10" numLanes="2" speed="13.89"/>
    <edge id="a_exit" from="a2" to="a3" type="highway.secondary" priority="10" numLanes="1" speed="13.89"/>
    <edge id="b_approach" from="b0" to="b1" type="highway.primary" priority="11" numLanes="3" speed="16.67"/>
    <edge id="b_drop" from="b1" to="b2" type="highway.primary" priority="11" numLanes="3" speed="16.67"/>
    <edge id="b_exit" from="b2" to="b3" type="highway.primary" priority="11" numLanes="2" speed="16.67"/>
    <edge id="c_approach" from="c0" to="c1" type="highway.secondary" priority="10" numLanes="2" speed="13.89"/>
    <edge id="c_split" from="c1" to="c2" type="highway.secondary" priority="10" numLanes="2" speed="13.89"/>
    <edge id="c_straight" from="c2" to="c3" type="highway.secondary" priority="10" numLanes="1" speed="13.89"/>
    <edge id="c_right" from="c2" to="c4" type="highway.residential" priority="5" numLanes="1" speed="13.89"/>
</edges>
