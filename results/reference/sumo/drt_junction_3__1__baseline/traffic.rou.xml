<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario drt_junction_3, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="153021549 40191606#0 40191606#2 414563781 206889086#1 541676219"/>
    <route id="bg_route1" edges="318210356 72230304#1 461514282#0 461514282#1"/>
    <route id="bg_route2" edges="318210356 206889086#1 541676219 318210389#0 142575672#0 142575672#3 318210373#0 318210373#1 -142575661#1 33690600"/>
    <route id="bg_route3" edges="318210356 40191607#1"/>
    <route id="bg_route4" edges="318210361#0 318210361#1 143308549#1 143308549#2 143308549#4 52036180#1 52036180#2 52036180#4 72230304#1 461514282#0 461514282#1"/>
    <route id="bg_route5" edges="153021549 40191606#0 40191606#2 414563781 72230304#1 461514282#0 461514282#1"/>
    <route id="bg_route6" edges="-33690600 142575661#1 -318210373#1 -318210373#0 -142575672#3 -142575672#2 52036180#1 52036180#2 52036180#4 72230304#1 461514282#0 461514282#1"/>
    <route id="bg_route7" edges="318210361#0 318210361#1 143308549#1 143308549#2 143308549#4 52036180#1 52036180#2 52036180#4 40191607#1"/>
    <route id="bg_route8" edges="153021549 40191606#0 40191606#2 414563781 206889086#1 541676219 318210389#0 142575672#0 142575672#3 318210373#0 318210373#1 -142575661#1 33690600"/>
    <route id="bg_route9" edges="153021549 40191606#0 40191606#2 414563781 40191607#1"/>
    <route id="bg_route10" edges="-33690600 142575661#1 -318210373#1 -318210373#0 -142575672#3 -142575672#2 52036180#1 52036180#2 52036180#4 40191607#1"/>
    <route id="bg_route11" edges="-142575661#1 33690600"/>
    <route id="bg_route12" edges="-318210373#1 -318210373#0 -142575672#3 -142575672#2 52036180#1 52036180#2 52036180#4 40191607#1"/>
    <route id="bg_route13" edges="143308549#1 143308549#2 143308549#4 52036180#1 52036180#2 52036180#4 72230304#1 461514282#0 461514282#1"/>
    <route id="bg_route14" edges="40191606#0 40191606#2 414563781 206889086#1 541676219 318210389#0 142575672#0 142575672#3 318210373#0 318210373#1 -142575661#1 33690600"/>
    <route id="bg_route15" edges="40191607#1"/>
    <route id="bg_route16" edges="461514282#1"/>
    <route id="bg_route17" edges="52036180#2 52036180#4 72230304#1 461514282#0 461514282#1"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route11" depart="0.1" departLane="1" departPos="7.2" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route12" depart="0.1" departLane="1" departPos="76.6" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route10" depart="0.1" departLane="1" departPos="29.4" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route13" depart="0.1" departLane="1" departPos="117.2" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="1" departPos="118.7" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="2" departPos="180.7" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route8" depart="0.1" departLane="3" departPos="20.5" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="3" departPos="270.9" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route14" depart="0.1" departLane="1" departPos="38.4" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="1" departPos="213.2" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="1" departPos="519.5" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="2" departPos="7.1" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="2" departPos="246.2" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="2" departPos="522.1" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="3" departPos="87.2" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="3" departPos="341.7" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="3" departPos="548.3" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route16" depart="0.1" departLane="1" departPos="65.4" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route17" depart="0.1" departLane="2" departPos="33.2" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route8" depart="1.9" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route3" depart="7.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route0" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
