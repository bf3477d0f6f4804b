<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T18:22:14.792904+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="cross.nod.xml"/>
        <edge-files value="cross.edg.xml"/>
    </input>

    <output>
        <output-file value="cross_tls.net.xml"/>
    </output>

    <tls_building>
        <tls.set value="C"/>
    </tls_building>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="250.00,250.00" convBoundary="0.00,0.00,500.00,500.00" origBoundary="-250.00,-250.00,250.00,250.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="6.51" length="9.03" shape="248.40,260.40 248.05,257.95 247.00,256.20 245.25,255.15 242.80,254.80"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="20.80" shape="248.40,260.40 248.40,239.60"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="8.67" length="5.56" shape="248.40,260.40 248.95,255.15 249.06,254.89"/>
    </edge>
    <edge id=":C_14" function="internal">
        <lane id=":C_14_0" index="0" speed="8.67" length="11.29" shape="249.06,254.89 250.60,251.40 253.35,249.15 257.20,248.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="6.51" length="9.03" shape="257.20,254.80 254.75,255.15 253.00,256.20 251.95,257.95 251.60,260.40"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="14.40" shape="257.20,254.80 242.80,254.80"/>
        <lane id=":C_4_1" index="1" speed="13.89" length="14.40" shape="257.20,251.60 242.80,251.60"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.67" length="3.71" shape="257.20,251.60 253.56,250.89"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" speed="8.67" length="13.14" shape="253.56,250.89 253.35,250.85 250.60,248.60 248.95,244.85 248.40,239.60"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="6.51" length="9.03" shape="251.60,239.60 251.95,242.05 253.00,243.80 254.75,244.85 257.20,245.20"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="13.89" length="20.80" shape="251.60,239.60 251.60,260.40"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="8.67" length="5.56" shape="251.60,239.60 251.05,244.85 250.94,245.11"/>
    </edge>
    <edge id=":C_16" function="internal">
        <lane id=":C_16_0" index="0" speed="8.67" length="11.29" shape="250.94,245.11 249.40,248.60 246.65,250.85 242.80,251.60"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="6.51" length="9.03" shape="242.80,245.20 245.25,244.85 247.00,243.80 248.05,242.05 248.40,239.60"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="13.89" length="14.40" shape="242.80,245.20 257.20,245.20"/>
        <lane id=":C_11_1" index="1" speed="13.89" length="14.40" shape="242.80,248.40 257.20,248.40"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="8.67" length="3.71" shape="242.80,248.40 246.44,249.11"/>
    </edge>
    <edge id=":C_17" function="internal">
        <lane id=":C_17_0" index="0" speed="8.67" length="13.14" shape="246.44,249.11 246.65,249.15 249.40,251.40 251.05,255.15 251.60,260.40"/>
    </edge>

    <edge id="CE" from="C" to="E" priority="3">
        <lane id="CE_0" index="0" speed="13.89" length="242.80" shape="257.20,245.20 500.00,245.20"/>
        <lane id="CE_1" index="1" speed="13.89" length="242.80" shape="257.20,248.40 500.00,248.40"/>
    </edge>
    <edge id="CN" from="C" to="N" priority="1">
        <lane id="CN_0" index="0" speed="13.89" length="239.60" shape="251.60,260.40 251.60,500.00"/>
    </edge>
    <edge id="CS" from="C" to="S" priority="1">
        <lane id="CS_0" index="0" speed="13.89" length="239.60" shape="248.40,239.60 248.40,0.00"/>
    </edge>
    <edge id="CW" from="C" to="W" priority="3">
        <lane id="CW_0" index="0" speed="13.89" length="242.80" shape="242.80,254.80 0.00,254.80"/>
        <lane id="CW_1" index="1" speed="13.89" length="242.80" shape="242.80,251.60 0.00,251.60"/>
    </edge>
    <edge id="EC" from="E" to="C" priority="3">
        <lane id="EC_0" index="0" speed="13.89" length="242.80" shape="500.00,254.80 257.20,254.80"/>
        <lane id="EC_1" index="1" speed="13.89" length="242.80" shape="500.00,251.60 257.20,251.60"/>
    </edge>
    <edge id="NC" from="N" to="C" priority="1">
        <lane id="NC_0" index="0" speed="13.89" length="239.60" shape="248.40,500.00 248.40,260.40"/>
    </edge>
    <edge id="SC" from="S" to="C" priority="1">
        <lane id="SC_0" index="0" speed="13.89" length="239.60" shape="251.60,0.00 251.60,239.60"/>
    </edge>
    <edge id="WC" from="W" to="C" priority="3">
        <lane id="WC_0" index="0" speed="13.89" length="242.80" shape="0.00,245.20 242.80,245.20"/>
        <lane id="WC_1" index="1" speed="13.89" length="242.80" shape="0.00,248.40 242.80,248.40"/>
    </edge>

    <tlLogic id="C" type="static" programID="0" offset="0">
        <phase duration="42" state="rrrGGGgrrrGGGg"/>
        <phase duration="3"  state="rrryyyyrrryyyy"/>
        <phase duration="42" state="GGgrrrrGGgrrrr"/>
        <phase duration="3"  state="yyyrrrryyyrrrr"/>
    </tlLogic>

    <junction id="C" type="traffic_light" x="250.00" y="250.00" incLanes="NC_0 EC_0 EC_1 SC_0 WC_0 WC_1" intLanes=":C_0_0 :C_1_0 :C_14_0 :C_3_0 :C_4_0 :C_4_1 :C_15_0 :C_7_0 :C_8_0 :C_16_0 :C_10_0 :C_11_0 :C_11_1 :C_17_0" shape="246.80,260.40 253.20,260.40 253.64,258.18 254.20,257.40 254.98,256.84 255.98,256.51 257.20,256.40 257.20,243.60 254.98,243.16 254.20,242.60 253.64,241.82 253.31,240.82 253.20,239.60 246.80,239.60 246.36,241.82 245.80,242.60 245.02,243.16 244.02,243.49 242.80,243.60 242.80,256.40 245.02,256.84 245.80,257.40 246.36,258.18 246.69,259.18">
        <request index="0"  response="00000000110000" foes="00000000110000" cont="0"/>
        <request index="1"  response="11110001110000" foes="11111001110000" cont="0"/>
        <request index="2"  response="11100101110000" foes="11100101110000" cont="1"/>
        <request index="3"  response="00000000000000" foes="10000100000000" cont="0"/>
        <request index="4"  response="00000000000100" foes="10001100000111" cont="0"/>
        <request index="5"  response="00001000000100" foes="10001100000111" cont="0"/>
        <request index="6"  response="01111000000100" foes="01111100000110" cont="1"/>
        <request index="7"  response="01100000000000" foes="01100000000000" cont="0"/>
        <request index="8"  response="11100001111000" foes="11100001111100" cont="0"/>
        <request index="9"  response="11100001110010" foes="11100001110010" cont="1"/>
        <request index="10" response="00000000000000" foes="00000001000010" cont="0"/>
        <request index="11" response="00001000000000" foes="00001111000110" cont="0"/>
        <request index="12" response="00001000000100" foes="00001111000110" cont="0"/>
        <request index="13" response="00001000111100" foes="00001100111110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="500.00" y="250.00" incLanes="CE_0 CE_1" intLanes="" shape="500.00,250.00 500.00,243.60 500.00,250.00"/>
    <junction id="N" type="dead_end" x="250.00" y="500.00" incLanes="CN_0" intLanes="" shape="250.00,500.00 253.20,500.00 250.00,500.00"/>
    <junction id="S" type="dead_end" x="250.00" y="0.00" incLanes="CS_0" intLanes="" shape="250.00,0.00 246.80,0.00 250.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="250.00" incLanes="CW_0 CW_1" intLanes="" shape="0.00,250.00 0.00,256.40 0.00,250.00"/>

    <junction id=":C_14_0" type="internal" x="249.06" y="254.89" incLanes=":C_2_0 SC_0" intLanes=":C_4_0 :C_4_1 :C_6_0 :C_7_0 :C_8_0 :C_11_0 :C_11_1 :C_13_0"/>
    <junction id=":C_15_0" type="internal" x="253.56" y="250.89" incLanes=":C_6_0 WC_0 WC_1" intLanes=":C_1_0 :C_2_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_11_1"/>
    <junction id=":C_16_0" type="internal" x="250.94" y="245.11" incLanes=":C_9_0 NC_0" intLanes=":C_0_0 :C_1_0 :C_4_0 :C_4_1 :C_6_0 :C_11_0 :C_11_1 :C_13_0"/>
    <junction id=":C_17_0" type="internal" x="246.44" y="249.11" incLanes=":C_13_0 EC_0 EC_1" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_4_1 :C_8_0 :C_9_0"/>

    <connection from="EC" to="CN" fromLane="0" toLane="0" via=":C_3_0" tl="C" linkIndex="3" dir="r" state="O"/>
    <connection from="EC" to="CW" fromLane="0" toLane="0" via=":C_4_0" tl="C" linkIndex="4" dir="s" state="O"/>
    <connection from="EC" to="CW" fromLane="1" toLane="1" via=":C_4_1" tl="C" linkIndex="5" dir="s" state="O"/>
    <connection from="EC" to="CS" fromLane="1" toLane="0" via=":C_6_0" tl="C" linkIndex="6" dir="l" state="o"/>
    <connection from="NC" to="CW" fromLane="0" toLane="0" via=":C_0_0" tl="C" linkIndex="0" dir="r" state="o"/>
    <connection from="NC" to="CS" fromLane="0" toLane="0" via=":C_1_0" tl="C" linkIndex="1" dir="s" state="o"/>
    <connection from="NC" to="CE" fromLane="0" toLane="1" via=":C_2_0" tl="C" linkIndex="2" dir="l" state="o"/>
    <connection from="SC" to="CE" fromLane="0" toLane="0" via=":C_7_0" tl="C" linkIndex="7" dir="r" state="o"/>
    <connection from="SC" to="CN" fromLane="0" toLane="0" via=":C_8_0" tl="C" linkIndex="8" dir="s" state="o"/>
    <connection from="SC" to="CW" fromLane="0" toLane="1" via=":C_9_0" tl="C" linkIndex="9" dir="l" state="o"/>
    <connection from="WC" to="CS" fromLane="0" toLane="0" via=":C_10_0" tl="C" linkIndex="10" dir="r" state="O"/>
    <connection from="WC" to="CE" fromLane="0" toLane="0" via=":C_11_0" tl="C" linkIndex="11" dir="s" state="O"/>
    <connection from="WC" to="CE" fromLane="1" toLane="1" via=":C_11_1" tl="C" linkIndex="12" dir="s" state="O"/>
    <connection from="WC" to="CN" fromLane="1" toLane="0" via=":C_13_0" tl="C" linkIndex="13" dir="l" state="o"/>

    <connection from=":C_0" to="CW" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="CS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="CE" fromLane="0" toLane="1" via=":C_14_0" dir="l" state="m"/>
    <connection from=":C_14" to="CE" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_3" to="CN" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="CW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_4" to="CW" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_6" to="CS" fromLane="0" toLane="0" via=":C_15_0" dir="l" state="m"/>
    <connection from=":C_15" to="CS" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_7" to="CE" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_8" to="CN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_9" to="CW" fromLane="0" toLane="1" via=":C_16_0" dir="l" state="m"/>
    <connection from=":C_16" to="CW" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_10" to="CS" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_11" to="CE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="CE" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_13" to="CN" fromLane="0" toLane="0" via=":C_17_0" dir="l" state="m"/>
    <connection from=":C_17" to="CN" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
