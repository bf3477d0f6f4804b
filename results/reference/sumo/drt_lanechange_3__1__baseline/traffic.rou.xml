<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario drt_lanechange_3, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="-318210369#1 -318210369#0 -190083608#2 -190083608#1"/>
    <route id="bg_route1" edges="-190083608#1"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route1" depart="0.1" departLane="1" departPos="73.5" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route0" depart="21.1" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route0" depart="28.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route0" depart="58.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route0" depart="81.4" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route0" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
