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
    <edge id="e1" from="b" to="c" priority="-1">
        <lane id="e1_0" index="0" allow="bicycle" speed="30.00" length="93.80" shape="101.50,92.00 195.30,92.00"/>
        <lane id="e1_1" index="1" speed="30.00" length="93.80" shape="101.50,95.20 195.30,95.20"/>
        <lane id="e1_2" index="2" speed="30.00" length="93.80" shape="101.50,98.40 195.30,98.40"/>
    </edge>
    <edge id="e2" from="c" to="d" priority="-1">
        <lane id="e2_0" index="0" speed="30.00" length="95.30" shape="204.70,95.20 300.00,95.20"/>
        <lane id="e2_1" index="1" speed="30.00" length="95.30" shape="204.70,98.40 300.00,98.40"/>
    </edge>
    <edge id="iso" from="x" to="y" priority="-1">
        <lane id="iso_0" index="0" speed="14.00" length="100.00" shape="0.00,298.40 100.00,298.40"/>
    </edge>
    <edge id="side" from="c" to="t" priority="-1">
        <lane id="side_0" index="0" speed="14.00" length="88.90" shape="198.40,88.90 198.40,0.00"/>
    </edge>

    <junction id="a" type="dead_end" x="0.00" y="100.00" incLanes="" intLanes="" shape="0.00,100.00 0.00,93.60"/>
    <junction id="b" type="priority" x="100.00" y="100.00" incLanes="e0_0 e0_1" intLanes=":b_0_0 :b_0_1 :b_0_2" shape="101.50,100.00 101.50,90.40 98.50,93.60 98.50,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="c" type="priority" x="200.00" y="100.00" incLanes="e1_0 e1_1 e1_2" intLanes=":c_0_0 :c_1_0 :c_6_0 :c_3_0 :c_3_1 :c_5_0" shape="200.00,101.50 203.20,101.50 203.37,100.67 203.57,100.38 203.87,100.17 204.24,100.04 204.70,100.00 204.70,93.60 202.09,93.08 201.18,92.43 200.52,91.51 200.13,90.34 200.00,88.90 196.80,88.90 196.63,89.73 196.43,90.03 196.13,90.23 195.76,90.36 195.30,90.40 195.30,100.00 197.91,100.17 198.82,100.38 199.48,100.67 199.87,101.04">
        <request index="0" response="000000" foes="000100" cont="0"/>
        <request index="1" response="001000" foes="001100" cont="0"/>
        <request index="2" response="000011" foes="000011" cont="1"/>
        <request index="3" response="000000" foes="000010" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="d" type="dead_end" x="300.00" y="100.00" incLanes="e2_0 e2_1" intLanes="" shape="300.00,93.60 300.00,100.00"/>
    <junction id="t" type="dead_end" x="200.00" y="0.00" incLanes="side_0" intLanes="" shape="196.80,0.00 200.00,0.00"/>
    <junction id="u" type="dead_end" x="200.00" y="200.00" incLanes="bike_0" intLanes="" shape="203.20,200.00 200.00,200.00"/>
    <junction id="x" type="dead_end" x="0.00" y="300.00" incLanes="" intLanes="" shape="0.00,300.00 0.00,296.80"/>
    <junction id="y" type="dead_end" x="100.00" y="300.00" incLanes="iso_0" intLanes="" shape="100.00,296.80 100.00,300.00"/>

    <junction id=":c_6_0" type="internal" x="196.66" y="94.81" incLanes=":c_2_0 e1_0" intLanes=":c_0_0 :c_1_0"/>

    <connection from="e0" to="e1" fromLane="0" toLane="0" via=":b_0_0" dir="s" state="M"/>
    <connection from="e0" to="e1" fromLane="0" toLane="1" via=":b_0_1" dir="s" state="M"/>
    <connection from="e0" to="e1" fromLane="1" toLane="2" via=":b_0_2" dir="s" state="M"/>
    <connection from="e1" to="side" fromLane="0" toLane="0" via=":c_0_0" dir="r" state="M"/>
    <connection from="e1" to="e2" fromLane="0" toLane="0" via=":c_1_0" dir="s" state="m"/>
    <connection from="e1" to="side" fromLane="1" toLane="0" via=":c_2_0" dir="r" state="m"/>
    <connection from="e1" to="e2" fromLane="1" toLane="0" via=":c_3_0" dir="s" state="M"/>
    <connection from="e1" to="e2" fromLane="2" toLane="1" via=":c_3_1" dir="s" state="M"/>
    <connection from="e1" to="bike" fromLane="2" toLane="0" via=":c_5_0" dir="l" state="M"/>

    <connection from=":b_0" to="e1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b_0" to="e1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b_0" to="e1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":c_0" to="side" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_1" to="e2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_2" to="side" fromLane="0" toLane="0" via=":c_6_0" dir="r" state="m"/>
    <connection from=":c_6" to="side" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_3" to="e2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_3" to="e2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":c_5" to="bike" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
