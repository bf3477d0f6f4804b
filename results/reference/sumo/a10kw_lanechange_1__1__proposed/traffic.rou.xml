<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario a10kw_lanechange_1, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="256366927"/>
    <route id="bg_route1" edges="256366921#0 38234312 256366927"/>
    <route id="bg_route2" edges="360414561 256366923#0 256366926#0 256366926#1 256366928#0 256366925"/>
    <route id="bg_route3" edges="256366921#0 38234312 225981818#1 225981818#2 225981818#3 -8008670#1"/>
    <route id="bg_route4" edges="360414561 256366923#0 256366927"/>
    <route id="bg_route5" edges="8008670#0 -256366931#3 -256366931#1 -256366931#0 256366930 256366926#0 256366926#1 256366928#0 256366925"/>
    <route id="bg_route6" edges="8008670#0 -256366931#3 -256366931#1 -256366931#0 256366930 256366927"/>
    <route id="bg_route7" edges="360414561 256366923#0 225981818#1 225981818#2 225981818#3 -8008670#1"/>
    <route id="bg_route8" edges="-256366931#3 -256366931#1 -256366931#0 256366930 256366926#0 256366926#1 256366928#0 256366925"/>
    <route id="bg_route9" edges="-8008670#1"/>
    <route id="bg_route10" edges="225981818#1 225981818#2 225981818#3 -8008670#1"/>
    <route id="bg_route11" edges="256366923#0 256366926#0 256366926#1 256366928#0 256366925"/>
    <route id="bg_route12" edges="256366925"/>
    <route id="bg_route13" edges="38234312 256366927"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route8" depart="0.1" departLane="0" departPos="15.7" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="0" departPos="94.6" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="0" departPos="198.7" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="0" departPos="331.0" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="0" departPos="461.8" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route10" depart="0.1" departLane="0" departPos="48.7" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route11" depart="0.1" departLane="0" departPos="15.7" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route12" depart="0.1" departLane="0" departPos="181.2" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route12" depart="0.1" departLane="1" departPos="125.7" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="0" departPos="501.3" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="1" departPos="125.4" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="1" departPos="408.7" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="0" departPos="38.4" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="0" departPos="303.4" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="0" departPos="521.6" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="1" departPos="111.8" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="1" departPos="414.7" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route13" depart="0.1" departLane="0" departPos="7.1" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route13" depart="0.1" departLane="1" departPos="168.2" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="0" departPos="46.5" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="0" departPos="156.7" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="0" departPos="304.9" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="0" departPos="459.0" departSpeed="max"/>
    <vehicle id="bg.23" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="0" departPos="577.0" departSpeed="max"/>
    <vehicle id="bg.24" type="gbmp_bg" route="bg_route0" depart="21.1" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.25" type="gbmp_bg" route="bg_route0" depart="28.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.26" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.27" type="gbmp_bg" route="bg_route5" depart="58.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.28" type="gbmp_bg" route="bg_route7" depart="81.4" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.29" type="gbmp_bg" route="bg_route4" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
