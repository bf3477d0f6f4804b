<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-21T19:11:40.001353+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="kink.nod.xml"/>
        <edge-files value="kink.edg.xml"/>
    </input>

    <output>
        <output-file value="kink.net.xml"/>
    </output>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,290.00,50.00" origBoundary="0.00,0.00,290.00,50.00" projParameter="!"/>

    <edge id="AB" from="A" to="B" priority="1" shape="0.00,0.00 150.00,0.00 290.00,50.00">
        <lane id="AB_0" index="0" speed="13.89" length="299.21" shape="0.00,-1.60 150.28,-1.60 290.54,48.49"/>
    </edge>

    <junction id="A" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,-0.00 0.00,-3.20"/>
    <junction id="B" type="dead_end" x="290.00" y="50.00" incLanes="AB_0" intLanes="" shape="291.08,46.99 290.00,50.00"/>

</net>
