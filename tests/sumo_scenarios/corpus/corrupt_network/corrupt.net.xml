<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T17:58:23.528148+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="tiny.nod.xml"/>
        <edge-files value="tiny.edg.xml"/>
    </input>

    <output>
        <output-file value="tiny.net.xml"/>
    </output>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,100.00" convBoundary="0.00,0.00,300.00,300.00" origBoundary="0.00,-100.00,300.00,200.00" projParameter="!"/>

    <edge id=":b_0" function="internal">
        <lane id=":b_0_0" index="0" allow="bicycle" speed="30.00" length="3.46" shape="98.50,95.20 101.50,92.00"/>
        <lane id=":b_0_1" index="1" speed="30.00" length="3.46" shape="98.50,95.20 101.50,95.20"/>
        <lane id=":b_0_2" index="2" speed="30.00" length="3.46" shape="98.50,98.40 101.50,98.40"/>
    </edge>
    <edge id=":c_0" function="internal">
        <lane id=":c_0_0" index="0" allow="bicycle" speed="5.04" length="5.00" shape="195.30,92.00 196.66,91.81 197.62,91.22 198.21,90.26 198.40,88.90"/>
    </edge>
    <edge id=":c_1" function="internal">
        <lane id=":c_1_0" index="0" allow="bicycle" speed="30.00" length="10.10" shape="195.30,92.00 198.17,92.50 200.00,93.60 201.83,94.70 204.70,95.20"/>
    </edge>
    <edge id=":c_2" function="internal">
        <lane id=":c_2_0" index="0" speed="6.08" length="1.41" shape="195.30,95.20 196.66,94.81"/>
    </edge>
    <edge id=":c_3" function="internal">
        <lane id=":c_3_0" index="0" speed="30.00" length="9.40" shape="195.30,95.20 204.70,95.20"/>
        <lane id=":c_3_1" index="1" speed="30.00" length="9.40" shape="195.30,98.40 204.70,98.40"/>
    </edge>
    <edge id=":c_5" function="internal">
        <lane id=":c_5_0" index="0" allow="bicycle" speed="6.08" length="7.76" shape="195.30,98.40 198.06,98.59 200.03,99.18 201.21,100.14 201.60,101.50"/>
    </edge>
    <edge id=":c_6" function="internal">
        <lane id=":c_6_0" index="0" speed="6.08" length="6.34" shape="196.66,94.81 197.62,93.62 198.21,91.66 198.40,88.90"/>
    </edge>

    <edge id="bike" from="c" to="u" priority="-1">
        <lane id="bike_0" index="0" allow="bicycle" speed="6.00" length="98.50" shape="201.60,101.50 201.60,200.00"/>
    </edge>
    <edge id="e0" from="a" to="b" priority="-1">
        <lane id="e0_0" index="0" speed="30.00" length="98.50" shape="0.00,95.20 98.50,95.20"/>
        <lane id="e0_1" index="1" speed="30.00" length="98.50" shape="0.00,98.40 98.50,98.40"/>
    </edge>
    <edge id="e1" 