<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario drt_junction_1, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="38160000 -172013798#3 -172013798#2 -172013798#0 -147859765#5 -147859765#4 -147859765#2 -147859765#1 -147859765#0 582467484#1 147859763#1 147859763#2 147859763#3 147859763#4 147859763#5"/>
    <route id="bg_route1" edges="142575693#4 142575693#5 143308546#13 143308546#14 143308546#15 143308542#3 143308542#4 143308542#6 143308542#7 142575691#0 142575691#1 142575691#2 -142575656#15 -142575656#14 -142575656#12 -142575656#11 -142575656#10 -142575656#9 -142575656#8 -142575656#7 142575704#2 142575704#3 142575704#4 142575704#5 142575704#7 142575704#9 142575704#11 142575704#12 142575704#13 142575704#14"/>
    <route id="bg_route2" edges="142575690#7 142575690#8 142575693#5 143308546#13 143308546#14 143308546#15 143308542#3 143308542#4 143308542#6 143308542#7 142575691#0 142575691#1 142575691#2 -142575656#15 -142575656#14 -142575656#12 -142575656#11 -142575656#10 -142575656#9 -142575656#8 -142575656#7 142575704#2 142575704#3 142575704#4 142575704#5 142575704#7 142575704#9 142575704#11 142575704#12 142575704#13 142575704#14"/>
    <route id="bg_route3" edges="-142575656#8 -142575656#7 142575704#2 142575704#3 142575704#4 142575704#5 142575704#7 142575704#9 142575704#11 142575704#12 142575704#13 142575704#14"/>
    <route id="bg_route4" edges="-147859765#2 -147859765#1 -147859765#0 582467484#1 147859763#1 147859763#2 147859763#3 147859763#4 147859763#5"/>
    <route id="bg_route5" edges="142575691#1 142575691#2 -142575656#15 -142575656#14 -142575656#12 -142575656#11 -142575656#10 -142575656#9 -142575656#8 -142575656#7 142575704#2 142575704#3 142575704#4 142575704#5 142575704#7 142575704#9 142575704#11 142575704#12 142575704#13 142575704#14"/>
    <route id="bg_route6" edges="142575704#11 142575704#12 142575704#13 142575704#14"/>
    <route id="bg_route7" edges="142575704#13 142575704#14"/>
    <route id="bg_route8" edges="143308542#6 143308542#7 142575691#0 142575691#1 142575691#2 -142575656#15 -142575656#14 -142575656#12 -142575656#11 -142575656#10 -142575656#9 -142575656#8 -142575656#7 142575704#2 142575704#3 142575704#4 142575704#5 142575704#7 142575704#9 142575704#11 142575704#12 142575704#13 142575704#14"/>
    <route id="bg_route9" edges="147859763#2 147859763#3 147859763#4 147859763#5"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route3" depart="0.1" departLane="1" departPos="5.7" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route4" depart="0.1" departLane="1" departPos="33.5" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="1" departPos="15.7" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="1" departPos="20.5" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="1" departPos="45.1" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route8" depart="0.1" departLane="2" departPos="38.4" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="1" departPos="44.0" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route2" depart="1.9" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route1" depart="7.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route0" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
