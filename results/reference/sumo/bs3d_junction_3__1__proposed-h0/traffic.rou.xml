<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario bs3d_junction_3, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="-5088373#4 -5088373#3 -5088373#2 -5088373#1 -5088373#0 33070760#1 33070760#2"/>
    <route id="bg_route1" edges="4314834#2 4314834#3 23207363#0"/>
    <route id="bg_route2" edges="4314834#2 4314834#3 23204862"/>
    <route id="bg_route3" edges="61734682#3 166445407 23207363#0"/>
    <route id="bg_route4" edges="61734682#3 166445407 23204862"/>
    <route id="bg_route5" edges="4314834#2 4314834#3 29136063#0 29136063#1 29136063#2 29136063#3"/>
    <route id="bg_route6" edges="61734682#3 166445407 29136063#0 29136063#1 29136063#2 29136063#3"/>
    <route id="bg_route7" edges="4314834#2 4314834#3 30425847#0 -25363135#2 -25363135#1 -25363135#0 7745716#0 7745716#1 7745716#2 7745716#3 7745716#4 7745716#5 7745716#6"/>
    <route id="bg_route8" edges="61734682#3 166445407 30425847#0 -25363135#2 -25363135#1 -25363135#0 7745716#0 7745716#1 7745716#2 7745716#3 7745716#4 7745716#5 7745716#6"/>
    <route id="bg_route9" edges="4314834#2 4314834#3 30425847#0 30425847#1 30425847#2 30425847#3 30425847#4"/>
    <route id="bg_route10" edges="23209601#0 23209601#1 23209601#2 23209601#3 166445412 23207363#0"/>
    <route id="bg_route11" edges="23209601#0 23209601#1 23209601#2 23209601#3 166445412 23204862"/>
    <route id="bg_route12" edges="61734682#3 166445407 30425847#0 30425847#1 30425847#2 30425847#3 30425847#4"/>
    <route id="bg_route13" edges="23209601#0 23209601#1 23209601#2 23209601#3 166445412 29136063#0 29136063#1 29136063#2 29136063#3"/>
    <route id="bg_route14" edges="23209601#0 23209601#1 23209601#2 -25363135#2 -25363135#1 -25363135#0 7745716#0 7745716#1 7745716#2 7745716#3 7745716#4 7745716#5 7745716#6"/>
    <route id="bg_route15" edges="23209601#0 23209601#1 23209601#2 30425847#1 30425847#2 30425847#3 30425847#4"/>
    <route id="bg_route16" edges="166445407 30425847#0 30425847#1 30425847#2 30425847#3 30425847#4"/>
    <route id="bg_route17" edges="166445407 30425847#0 -25363135#2 -25363135#1 -25363135#0 7745716#0 7745716#1 7745716#2 7745716#3 7745716#4 7745716#5 7745716#6"/>
    <route id="bg_route18" edges="23204862"/>
    <route id="bg_route19" edges="23207363#0"/>
    <route id="bg_route20" edges="23209601#2 23209601#3 166445412 23207363#0"/>
    <route id="bg_route21" edges="23209601#2 23209601#3 166445412 23204862"/>
    <route id="bg_route22" edges="29136063#3"/>
    <route id="bg_route23" edges="30425847#0 30425847#1 30425847#2 30425847#3 30425847#4"/>
    <route id="bg_route24" edges="30425847#3 30425847#4"/>
    <route id="bg_route25" edges="30425847#4"/>
    <route id="bg_route26" edges="7745716#6"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route16" depart="0.1" departLane="0" departPos="29.4" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route17" depart="0.1" departLane="1" departPos="33.5" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route18" depart="0.1" departLane="0" departPos="91.3" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route18" depart="0.1" departLane="1" departPos="85.7" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="0" departPos="82.5" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="1" departPos="15.7" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="1" departPos="84.4" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route20" depart="0.1" departLane="0" departPos="45.1" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route21" depart="0.1" departLane="1" departPos="189.1" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="1" departPos="38.4" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route23" depart="0.1" departLane="1" departPos="71.9" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="0" departPos="44.0" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="1" departPos="107.0" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route25" depart="0.1" departLane="1" departPos="87.2" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route26" depart="0.1" departLane="0" departPos="93.7" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route12" depart="1.9" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route5" depart="7.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route0" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
