<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario helsinki_roundabout_2, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="-27193116#6 -26431224#1 17001909 122876617#0 -221192006#1"/>
    <route id="bg_route1" edges="17132580#0 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route2" edges="36730359 75509961#0 36730360 -27193116#10 -27193116#6 -26431224#1 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route3" edges="-149119261#4 -149119261#2 -149118540 -149118539 -75384662 -75384660 -27193116#10 -27193116#6 -26431224#1 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route4" edges="17132580#0 34732047#0 122876615 17001909 122876617#0 35062275 26431225#0 26431226 17000361#0 34144204#0 34144204#2 4247501#0"/>
    <route id="bg_route5" edges="4247500#0 127809159#2 -36730336#0 36730338 24449785 339719038#0 36730339 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route6" edges="4252332 23952344 122869893#0 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 26431228#0 26453276 149118539 149118540 149118541 149119261#3 24336604#0"/>
    <route id="bg_route7" edges="4252332 23952344 122869893#0 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 26431228#0 26453276 149118539 149118540 149118541 26427722#0"/>
    <route id="bg_route8" edges="-4243036#0 -36730336#0 36730338 24449785 339719038#0 36730339 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route9" edges="4252332 23952344 122869893#0 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 -36730361 -307563434#1 -122595210#1 189654327#0 -36730335#0 -127809159#1"/>
    <route id="bg_route10" edges="17132580#0 34732047#0 122876615 26431224#0 427775608#0 27193116#7 26431228#0 26453276 149118539 149118540 149118541 149119261#3 24336604#0"/>
    <route id="bg_route11" edges="17132580#0 34732047#0 122876615 26431224#0 427775608#0 27193116#7 26431228#0 26453276 149118539 149118540 149118541 26427722#0"/>
    <route id="bg_route12" edges="4252332 23952344 122869893#0 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 -36730361 -307563434#1 -122595210#1 189654327#0 36730336#1"/>
    <route id="bg_route13" edges="17132580#0 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 -374102057#1"/>
    <route id="bg_route14" edges="36730359 75509961#0 36730360 -27193116#10 -27193116#6 -26431224#1 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 -374102057#1"/>
    <route id="bg_route15" edges="-149119261#4 -149119261#2 -149118540 -149118539 -75384662 -75384660 -27193116#10 -27193116#6 -26431224#1 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 -374102057#1"/>
    <route id="bg_route16" edges="17132580#0 34732047#0 122876615 26431224#0 427775608#0 27193116#7 -36730361 -307563434#1 -122595210#1 189654327#0 -36730335#0 -127809159#1"/>
    <route id="bg_route17" edges="17132580#0 34732047#0 122876615 26431224#0 427775608#0 27193116#7 -36730361 -307563434#1 -122595210#1 189654327#0 36730336#1"/>
    <route id="bg_route18" edges="4247500#0 127809159#2 -36730336#0 36730338 24449785 339719038#0 36730339 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 -374102057#1"/>
    <route id="bg_route19" edges="-374102056 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 26431228#0 26453276 149118539 149118540 149118541 149119261#3 24336604#0"/>
    <route id="bg_route20" edges="-374102056 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 26431228#0 26453276 149118539 149118540 149118541 26427722#0"/>
    <route id="bg_route21" edges="-4243036#0 -36730336#0 36730338 24449785 339719038#0 36730339 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 -374102057#1"/>
    <route id="bg_route22" edges="-374102056 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 -36730361 -307563434#1 -122595210#1 189654327#0 -36730335#0 -127809159#1"/>
    <route id="bg_route23" edges="-374102056 30288183#0 26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 -36730361 -307563434#1 -122595210#1 189654327#0 36730336#1"/>
    <route id="bg_route24" edges="-221192006#1"/>
    <route id="bg_route25" edges="-27193116#6 -26431224#1 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route26" edges="-36730336#0 36730338 24449785 339719038#0 36730339 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 -374102057#1"/>
    <route id="bg_route27" edges="-374102057#1"/>
    <route id="bg_route28" edges="17000361#0 34144204#0 34144204#2 4247501#0"/>
    <route id="bg_route29" edges="189654327#0 36730336#1"/>
    <route id="bg_route30" edges="24449785 339719038#0 36730339 34732047#0 122876615 17001909 122876617#0 35062275 30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route31" edges="26431226 26431227#0 122876615 26431224#0 427775608#0 27193116#7 26431228#0 26453276 149118539 149118540 149118541 26427722#0"/>
    <route id="bg_route32" edges="30471533 30967467#0 30967467#1 30288182#0 122869888 23952343"/>
    <route id="bg_route33" edges="34144204#2 4247501#0"/>
    <route id="bg_route34" edges="36730336#1"/>
    <route id="bg_route35" edges="427775608#0 27193116#7 -36730361 -307563434#1 -122595210#1 189654327#0 -36730335#0 -127809159#1"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="0" departPos="114.3" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route25" depart="0.1" departLane="0" departPos="197.6" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route26" depart="0.1" departLane="0" departPos="52.8" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="0" departPos="146.0" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="0" departPos="338.5" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route27" depart="0.1" departLane="0" departPos="17.5" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route27" depart="0.1" departLane="0" departPos="231.2" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route27" depart="0.1" departLane="0" departPos="443.7" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route8" depart="0.1" departLane="0" departPos="45.9" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route28" depart="0.1" departLane="0" departPos="71.9" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route10" depart="0.1" departLane="0" departPos="218.9" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route13" depart="0.1" departLane="1" departPos="7.1" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route1" depart="0.1" departLane="1" departPos="282.9" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route29" depart="0.1" departLane="0" departPos="55.8" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="0" departPos="84.8" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route31" depart="0.1" departLane="3" departPos="33.2" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route32" depart="0.1" departLane="1" departPos="64.9" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route33" depart="0.1" departLane="0" departPos="69.7" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route34" depart="0.1" departLane="0" departPos="10.3" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route18" depart="0.1" departLane="0" departPos="79.4" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route35" depart="0.1" departLane="0" departPos="165.5" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route4" depart="11.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route0" depart="42.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.23" type="gbmp_bg" route="bg_route0" depart="65.6" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.24" type="gbmp_bg" route="bg_route0" depart="122.2" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.25" type="gbmp_bg" route="bg_route5" depart="143.0" departLane="best" departPos="base" departSpeed="max"/>
</routes>
