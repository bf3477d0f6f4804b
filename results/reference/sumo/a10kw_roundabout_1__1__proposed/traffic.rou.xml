<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario a10kw_roundabout_1, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="240042192#0 151495015 253109038 253109040 4935300#0 4935300#2"/>
    <route id="bg_route1" edges="151495035#0 4935300#2"/>
    <route id="bg_route2" edges="151495035#0 151495035#1 151495035#2 253109041 4935299#0 4935299#1"/>
    <route id="bg_route3" edges="26216780#0 26216780#1 253109042 253109039 253109043 253109044 253109040 4935300#0 4935300#2"/>
    <route id="bg_route4" edges="26216780#0 26216780#1 253109042 253109039 253109043 253109044 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route5" edges="151495035#0 151495035#1 151495035#2 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 151495020 308396220 264308374"/>
    <route id="bg_route6" edges="256366928#0 256366925 240042192#0 151495020 308396220 264308374"/>
    <route id="bg_route7" edges="26216780#0 26216780#1 253109042 253109039 253109043 4935288 240042194#0 151495020 308396220 264308374"/>
    <route id="bg_route8" edges="256366928#0 256366925 240042192#0 151495015 253109038 253109040 4935300#0 4935300#2"/>
    <route id="bg_route9" edges="256366928#0 256366925 240042192#0 151495015 253109038 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route10" edges="151495035#0 151495035#1 151495035#2 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 308396219 256366921#0 38234312"/>
    <route id="bg_route11" edges="26216780#0 26216780#1 253109042 253109039 253109043 4935288 240042194#0 308396219 256366921#0 38234312"/>
    <route id="bg_route12" edges="264308375 151495034 -256366919 24498410#0 256366925 240042192#0 151495020 308396220 264308374"/>
    <route id="bg_route13" edges="264308375 151495034 -256366919 24498410#0 256366925 240042192#0 151495015 253109038 253109040 4935300#0 4935300#2"/>
    <route id="bg_route14" edges="264308375 151495034 -256366919 24498410#0 256366925 240042192#0 151495015 253109038 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route15" edges="290296351 240042212 151495018 222448597#0 151495015 253109038 253109040 4935300#0 4935300#2"/>
    <route id="bg_route16" edges="290296351 240042212 151495018 222448597#0 151495015 253109038 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route17" edges="290296351 240042212 151495018 222448597#0 308396219 256366921#0 38234312"/>
    <route id="bg_route18" edges="151495035#0 151495035#1 151495035#2 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route19" edges="26216780#0 26216780#1 253109042 253109039 253109043 4935288 240042194#0 308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route20" edges="290296351 240042212 151495018 222448597#0 308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route21" edges="151495015 253109038 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route22" edges="151495018 222448597#0 151495015 253109038 253109040 4935300#0 4935300#2"/>
    <route id="bg_route23" edges="151495034 -256366919 24498410#0 256366925 240042192#0 151495020 308396220 264308374"/>
    <route id="bg_route24" edges="222448597#0 151495015 253109038 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route25" edges="240042194#0 151495020 308396220 264308374"/>
    <route id="bg_route26" edges="240042212 151495018 222448597#0 151495015 253109038 253109040 4935300#0 4935300#2"/>
    <route id="bg_route27" edges="256366925 240042192#0 151495015 253109038 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route28" edges="256366925 240042192#0 151495020 308396220 264308374"/>
    <route id="bg_route29" edges="264308374"/>
    <route id="bg_route30" edges="264308376"/>
    <route id="bg_route31" edges="308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route32" edges="308396219 256366921#0 38234312"/>
    <route id="bg_route33" edges="38234312"/>
    <route id="bg_route34" edges="4054057 264308376"/>
    <route id="bg_route35" edges="4935299#1"/>
    <route id="bg_route36" edges="4935300#0 4935300#2"/>
    <route id="bg_route37" edges="4935300#2"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route21" depart="0.1" departLane="0" departPos="112.2" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="0" departPos="29.4" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route23" depart="0.1" departLane="0" departPos="33.5" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="1" departPos="15.7" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route25" depart="0.1" departLane="1" departPos="20.5" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route26" depart="0.1" departLane="0" departPos="45.1" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route27" depart="0.1" departLane="0" departPos="111.8" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route28" depart="0.1" departLane="1" departPos="218.9" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route4" depart="0.1" departLane="0" departPos="241.4" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route29" depart="0.1" departLane="0" departPos="52.7" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route29" depart="0.1" departLane="1" departPos="149.1" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route29" depart="0.1" departLane="2" departPos="77.2" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="0" departPos="65.4" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="0" departPos="354.5" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="0" departPos="658.1" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="0" departPos="964.0" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="1" departPos="86.1" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="1" departPos="349.1" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="1" departPos="544.0" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="1" departPos="818.2" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="2" departPos="185.1" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="2" departPos="490.8" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="2" departPos="784.8" departSpeed="max"/>
    <vehicle id="bg.23" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="0" departPos="235.0" departSpeed="max"/>
    <vehicle id="bg.24" type="gbmp_bg" route="bg_route20" depart="0.1" departLane="0" departPos="529.2" departSpeed="max"/>
    <vehicle id="bg.25" type="gbmp_bg" route="bg_route20" depart="0.1" departLane="0" departPos="822.3" departSpeed="max"/>
    <vehicle id="bg.26" type="gbmp_bg" route="bg_route20" depart="0.1" departLane="1" departPos="145.6" departSpeed="max"/>
    <vehicle id="bg.27" type="gbmp_bg" route="bg_route17" depart="0.1" departLane="1" departPos="355.1" departSpeed="max"/>
    <vehicle id="bg.28" type="gbmp_bg" route="bg_route16" depart="0.1" departLane="1" departPos="581.3" departSpeed="max"/>
    <vehicle id="bg.29" type="gbmp_bg" route="bg_route16" depart="0.1" departLane="1" departPos="829.3" departSpeed="max"/>
    <vehicle id="bg.30" type="gbmp_bg" route="bg_route20" depart="0.1" departLane="2" departPos="146.5" departSpeed="max"/>
    <vehicle id="bg.31" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="2" departPos="378.1" departSpeed="max"/>
    <vehicle id="bg.32" type="gbmp_bg" route="bg_route20" depart="0.1" departLane="2" departPos="684.0" departSpeed="max"/>
    <vehicle id="bg.33" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="2" departPos="900.9" departSpeed="max"/>
    <vehicle id="bg.34" type="gbmp_bg" route="bg_route31" depart="0.1" departLane="0" departPos="232.1" departSpeed="max"/>
    <vehicle id="bg.35" type="gbmp_bg" route="bg_route32" depart="0.1" departLane="1" departPos="196.6" departSpeed="max"/>
    <vehicle id="bg.36" type="gbmp_bg" route="bg_route33" depart="0.1" departLane="0" departPos="74.0" departSpeed="max"/>
    <vehicle id="bg.37" type="gbmp_bg" route="bg_route33" depart="0.1" departLane="1" departPos="116.9" departSpeed="max"/>
    <vehicle id="bg.38" type="gbmp_bg" route="bg_route34" depart="0.1" departLane="2" departPos="124.1" departSpeed="max"/>
    <vehicle id="bg.39" type="gbmp_bg" route="bg_route34" depart="0.1" departLane="3" departPos="175.4" departSpeed="max"/>
    <vehicle id="bg.40" type="gbmp_bg" route="bg_route35" depart="0.1" departLane="0" departPos="68.6" departSpeed="max"/>
    <vehicle id="bg.41" type="gbmp_bg" route="bg_route36" depart="0.1" departLane="0" departPos="33.0" departSpeed="max"/>
    <vehicle id="bg.42" type="gbmp_bg" route="bg_route37" depart="0.1" departLane="0" departPos="15.2" departSpeed="max"/>
    <vehicle id="bg.43" type="gbmp_bg" route="bg_route37" depart="0.1" departLane="1" departPos="39.2" departSpeed="max"/>
    <vehicle id="bg.44" type="gbmp_bg" route="bg_route4" depart="11.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.45" type="gbmp_bg" route="bg_route0" depart="42.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.46" type="gbmp_bg" route="bg_route0" depart="65.6" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.47" type="gbmp_bg" route="bg_route0" depart="122.2" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.48" type="gbmp_bg" route="bg_route5" depart="143.0" departLane="best" departPos="base" departSpeed="max"/>
</routes>
