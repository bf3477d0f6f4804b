<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario a10kw_roundabout_3, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="26216780#0 26216780#1 253109042 6272844#0 6272844#1 6272844#2 6272844#3"/>
    <route id="bg_route1" edges="151495035#0 151495035#1 151495035#2 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 151495020"/>
    <route id="bg_route2" edges="26216780#0 26216780#1 253109042 253109039 253109043 253109044 253109040 4935300#0 4935300#2"/>
    <route id="bg_route3" edges="26216780#0 26216780#1 253109042 253109039 253109043 4935288 240042194#0 151495020"/>
    <route id="bg_route4" edges="222448597#0 151495015 253109038 253109040 4935289 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 151495020"/>
    <route id="bg_route5" edges="26216780#0 26216780#1 253109042 253109039 253109043 253109044 253109040 4935289 253109041 4935299#0 4935299#1"/>
    <route id="bg_route6" edges="151495035#0 151495035#1 151495035#2 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 308396219"/>
    <route id="bg_route7" edges="26216780#0 26216780#1 253109042 253109039 253109043 4935288 240042194#0 308396219"/>
    <route id="bg_route8" edges="240042192#0 151495015 253109038 253109040 4935289 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 308396219"/>
    <route id="bg_route9" edges="151495035#2 253109041 253109045 253109042 253109039 253109043 4935288 240042194#0 308396219"/>
    <route id="bg_route10" edges="308396219"/>
    <route id="bg_route11" edges="4935299#1"/>
    <route id="bg_route12" edges="4935300#0 4935300#2"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="1" departPos="5.7" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="0" departPos="33.5" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="0" departPos="223.2" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route10" depart="0.1" departLane="0" departPos="125.4" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route10" depart="0.1" departLane="1" departPos="154.5" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route11" depart="0.1" departLane="0" departPos="145.0" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route12" depart="0.1" departLane="0" departPos="71.9" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route2" depart="11.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route0" depart="42.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route0" depart="65.6" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route0" depart="122.2" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route2" depart="143.0" departLane="best" departPos="base" departSpeed="max"/>
</routes>
