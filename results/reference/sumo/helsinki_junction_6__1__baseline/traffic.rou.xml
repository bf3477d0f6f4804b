<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario helsinki_junction_6, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="-36729010#0 -36729012 -36729011#0 -332402667 42919373#1"/>
    <route id="bg_route1" edges="193134988#0 29064946#0 317000782 -42919373#0 30568275#0 316590744 81522820#1"/>
    <route id="bg_route2" edges="193134988#0 29064946#0 317000782 21081120#1 316713564 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route3" edges="193134988#0 29064946#0 317000782 -42919373#0 30568275#0 316590744 36729015#1 234072361"/>
    <route id="bg_route4" edges="81527023#0 30903129#0 21081120#1 316713564 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route5" edges="-42919365 -217644146#1 -76334538 -42919373#0 30568275#0 316590744 81522820#1"/>
    <route id="bg_route6" edges="-42919365 -217644146#1 -76334538 21081120#1 316713564 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route7" edges="-42919365 -217644146#1 -76334538 -42919373#0 30568275#0 316590744 36729015#1 234072361"/>
    <route id="bg_route8" edges="166564262 28903078 122964118#0 211958287#0 62212736#2 62212739#0 81522820#1"/>
    <route id="bg_route9" edges="166564262 28903078 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route10" edges="166564262 28903078 122964118#0 211958287#0 62212736#2 62212739#0 36729015#1 234072361"/>
    <route id="bg_route11" edges="193134988#0 29064946#0 317000782 21081120#1 316713564 36729011#1 316713565 36729010#1 29400781#0 122886924#0 30287785#3"/>
    <route id="bg_route12" edges="81527023#0 30903129#0 42919373#1 217644146#0 15245482#0 76335649#0 -36729030 123911189#0 25614338#0 77615451#0 -77465095#1 -77615029 -62383932#2 -62384085#1"/>
    <route id="bg_route13" edges="81527023#0 30903129#0 42919373#1 217644146#0 15245482#0 76335649#0 -36729030 123911189#0 25614338#0 77615451#0 -77465095#1 -77615029 -62383932#2 -62383932#1"/>
    <route id="bg_route14" edges="81527023#0 30903129#0 21081120#1 316713564 36729011#1 316713565 36729010#1 29400781#0 122886924#0 30287785#3"/>
    <route id="bg_route15" edges="-42919365 -217644146#1 -76334538 21081120#1 316713564 36729011#1 316713565 36729010#1 29400781#0 122886924#0 30287785#3"/>
    <route id="bg_route16" edges="81527023#0 30903129#0 42919373#1 217644146#0 30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0"/>
    <route id="bg_route17" edges="166564262 28903078 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 29400781#0 122886924#0 30287785#3"/>
    <route id="bg_route18" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 62212739#0 81522820#1"/>
    <route id="bg_route19" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route20" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 62212739#0 36729015#1 234072361"/>
    <route id="bg_route21" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 29400781#0 122886924#0 30287785#3"/>
    <route id="bg_route22" edges="-36729030 123911189#0 25614338#0 77615451#0 -77465095#1 -77615029 -62383932#2 -62384085#1"/>
    <route id="bg_route23" edges="-42919373#0 30568275#0 316590744 81522820#1"/>
    <route id="bg_route24" edges="-62383932#1"/>
    <route id="bg_route25" edges="-62384085#1"/>
    <route id="bg_route26" edges="-76334538 -42919373#0 30568275#0 316590744 81522820#1"/>
    <route id="bg_route27" edges="-77615029 -62383932#2 -62383932#1"/>
    <route id="bg_route28" edges="25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route29" edges="30568275#0 316590744 36729015#1 234072361"/>
    <route id="bg_route30" edges="30903129#0 42919373#1 217644146#0 15245482#0 76335649#0 -36729030 123911189#0 25614338#0 77615451#0 -77465095#1 -77615029 -62383932#2 -62383932#1"/>
    <route id="bg_route31" edges="30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0"/>
    <route id="bg_route32" edges="38156742 38156743#0"/>
    <route id="bg_route33" edges="38156743#0"/>
    <route id="bg_route34" edges="51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 62212739#0 36729015#1 234072361"/>
    <route id="bg_route35" edges="62212736#2 62212739#0 81522820#1"/>
    <route id="bg_route36" edges="62212739#0 81522820#1"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="1" departPos="5.7" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route23" depart="0.1" departLane="0" departPos="113.5" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="0" departPos="77.9" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route25" depart="0.1" departLane="0" departPos="58.4" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route26" depart="0.1" departLane="0" departPos="54.8" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route27" depart="0.1" departLane="0" departPos="10.0" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="0" departPos="45.1" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route28" depart="0.1" departLane="0" departPos="38.4" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route28" depart="0.1" departLane="1" departPos="150.1" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route29" depart="0.1" departLane="0" departPos="84.8" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="0" departPos="109.6" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route31" depart="0.1" departLane="0" departPos="49.4" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route32" depart="0.1" departLane="1" departPos="14.8" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route33" depart="0.1" departLane="1" departPos="133.3" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route34" depart="0.1" departLane="0" departPos="127.1" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route35" depart="0.1" departLane="1" departPos="64.9" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route36" depart="0.1" departLane="1" departPos="121.7" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route17" depart="1.9" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route6" depart="7.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route0" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
