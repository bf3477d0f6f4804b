<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario drt_onramp_5, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="143308546#5 143308546#6 143308546#7 143308546#9 143308546#10 143308546#11 143308546#12 143308546#13 143308546#14 143308546#15 670062902#2 670062902#3"/>
    <route id="bg_route1" edges="320741895#0 -190083618#2 -24214694#5 -24214694#4 -24214694#3 143308590#0 143308532#0 143308532#2 143308532#5"/>
    <route id="bg_route2" edges="46039050#0 46039050#4 143308587#0 24214694#3 24214694#4 24214694#5 190083618#0 320741894#0"/>
    <route id="bg_route3" edges="670062908#1 670062907#1 670062907#2 670062907#3 670062907#4 670062907#5 670062907#6 143308546#3 143308546#5 143308546#6 143308546#7 143308546#9 143308546#10 143308546#11 143308546#12 143308546#13 143308546#14 143308546#15 670062902#2 670062902#3 143308587#0 24214694#3 24214694#4 24214694#5 190083618#0 320741894#0"/>
    <route id="bg_route4" edges="-318210378#2 -318210378#0 -318210377#0 -31050360#2 670062907#1 670062907#2 670062907#3 670062907#4 670062907#5 670062907#6 143308546#3 143308546#5 143308546#6 143308546#7 143308546#9 143308546#10 143308546#11 143308546#12 143308546#13 143308546#14 143308546#15 670062902#2 670062902#3 143308587#0 24214694#3 24214694#4 24214694#5 190083618#0 320741894#0"/>
    <route id="bg_route5" edges="320741895#0 -190083618#2 -24214694#5 -24214694#4 -24214694#3 143308590#0 143308542#0 143308542#3 143308542#4 143308542#6 143308542#7 143308542#8 143308542#11 143308542#13 143308542#14 143308542#15 143308542#16 143308552#1"/>
    <route id="bg_route6" edges="670062908#1 670062907#1 670062907#2 670062907#3 670062907#4 670062907#5 670062907#6 143308546#3 143308546#5 143308546#6 143308546#7 143308546#9 143308546#10 143308546#11 143308546#12 143308546#13 143308546#14 143308546#15 670062902#2 670062902#3 143308532#0 143308532#2 143308532#5"/>
    <route id="bg_route7" edges="-318210378#2 -318210378#0 -318210377#0 -31050360#2 670062907#1 670062907#2 670062907#3 670062907#4 670062907#5 670062907#6 143308546#3 143308546#5 143308546#6 143308546#7 143308546#9 143308546#10 143308546#11 143308546#12 143308546#13 143308546#14 143308546#15 670062902#2 670062902#3 143308532#0 143308532#2 143308532#5"/>
    <route id="bg_route8" edges="46039050#0 46039050#4 143308542#0 143308542#3 143308542#4 143308542#6 143308542#7 143308542#8 143308542#11 143308542#13 143308542#14 143308542#15 143308542#16 143308552#1"/>
    <route id="bg_route9" edges="-190083618#2 -24214694#5 -24214694#4 -24214694#3 143308590#0 143308532#0 143308532#2 143308532#5"/>
    <route id="bg_route10" edges="-31050360#2 670062907#1 670062907#2 670062907#3 670062907#4 670062907#5 670062907#6 143308546#3 143308546#5 143308546#6 143308546#7 143308546#9 143308546#10 143308546#11 143308546#12 143308546#13 143308546#14 143308546#15 670062902#2 670062902#3 143308587#0 24214694#3 24214694#4 24214694#5 190083618#0 320741894#0"/>
    <route id="bg_route11" edges="143308532#2 143308532#5"/>
    <route id="bg_route12" edges="143308532#5"/>
    <route id="bg_route13" edges="143308542#11 143308542#13 143308542#14 143308542#15 143308542#16 143308552#1"/>
    <route id="bg_route14" edges="143308542#4 143308542#6 143308542#7 143308542#8 143308542#11 143308542#13 143308542#14 143308542#15 143308542#16 143308552#1"/>
    <route id="bg_route15" edges="143308542#8 143308542#11 143308542#13 143308542#14 143308542#15 143308542#16 143308552#1"/>
    <route id="bg_route16" edges="143308552#1"/>
    <route id="bg_route17" edges="320741894#0"/>
    <route id="bg_route18" edges="46039050#4 143308542#0 143308542#3 143308542#4 143308542#6 143308542#7 143308542#8 143308542#11 143308542#13 143308542#14 143308542#15 143308542#16 143308552#1"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="1" departPos="5.7" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route10" depart="0.1" departLane="1" departPos="33.5" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route11" depart="0.1" departLane="1" departPos="82.5" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route11" depart="0.1" departLane="2" departPos="15.7" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route12" depart="0.1" departLane="1" departPos="180.7" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route12" depart="0.1" departLane="2" departPos="181.2" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route13" depart="0.1" departLane="1" departPos="45.1" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route14" depart="0.1" departLane="2" departPos="38.4" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="1" departPos="111.8" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route16" depart="0.1" departLane="1" departPos="33.2" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route16" depart="0.1" departLane="2" departPos="14.8" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route17" depart="0.1" departLane="2" departPos="64.9" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route1" depart="0.1" departLane="1" departPos="57.5" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="1" departPos="85.3" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route8" depart="0.1" departLane="2" departPos="87.6" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route18" depart="0.1" departLane="1" departPos="94.2" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route18" depart="0.1" departLane="2" departPos="69.7" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route0" depart="21.1" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route0" depart="28.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route6" depart="58.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route7" depart="81.4" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route4" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
