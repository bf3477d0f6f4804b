<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario a10kw_lanechange_4, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="264306385"/>
    <route id="bg_route1" edges="264306385 264308375 151495034"/>
    <route id="bg_route2" edges="264306385 264308375 264308383"/>
    <route id="bg_route3" edges="151495034"/>
    <route id="bg_route4" edges="264308375 264308383"/>
    <route id="bg_route5" edges="264308383"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route3" depart="0.1" departLane="0" departPos="158.6" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="0" departPos="178.6" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="0" departPos="460.0" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="0" departPos="708.1" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route1" depart="0.1" departLane="0" departPos="953.4" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="0" departPos="1183.2" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="1" departPos="85.7" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route1" depart="0.1" departLane="1" departPos="310.2" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="1" departPos="556.4" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="1" departPos="834.0" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="1" departPos="1117.4" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route1" depart="0.1" departLane="2" departPos="20.5" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="2" departPos="270.9" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route1" depart="0.1" departLane="2" departPos="473.0" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="2" departPos="691.0" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="2" departPos="999.9" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route4" depart="0.1" departLane="2" departPos="125.4" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="0" departPos="175.3" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="1" departPos="141.7" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="2" departPos="183.5" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route0" depart="21.1" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route0" depart="28.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.23" type="gbmp_bg" route="bg_route2" depart="58.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.24" type="gbmp_bg" route="bg_route2" depart="81.4" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.25" type="gbmp_bg" route="bg_route1" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
