<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario a10kw_onramp_1, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="256366918 24498409 4054057"/>
    <route id="bg_route1" edges="256366923#0 256366926#0 256366926#1 256366928#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route2" edges="4935288 240042194#0 308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route3" edges="264306385 264308375 151495034 -256366919 24498410#0 256366925 240042192#0 151495015"/>
    <route id="bg_route4" edges="264306385 264308375 151495034 -256366919 24498410#0 38234312 256366927"/>
    <route id="bg_route5" edges="264306385 264308375 151495034 -256366919 24498410#0 256366925 240042192#0 151495020 308396220 264308374 399250313"/>
    <route id="bg_route6" edges="264306385 264308375 264308383 4054057 264308376"/>
    <route id="bg_route7" edges="290296351 240042212 151495018 222448597#0 308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route8" edges="-256366919 24498410#0 256366925 240042192#0 151495015"/>
    <route id="bg_route9" edges="151495015"/>
    <route id="bg_route10" edges="151495034 -256366919 24498410#0 256366925 240042192#0 151495015"/>
    <route id="bg_route11" edges="151495034 -256366919 24498410#0 38234312 256366927"/>
    <route id="bg_route12" edges="240042192#0 151495020 308396220 264308374 399250313"/>
    <route id="bg_route13" edges="240042212 151495018 222448597#0 308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route14" edges="24498409 4054057"/>
    <route id="bg_route15" edges="24498410#0 38234312 256366927"/>
    <route id="bg_route16" edges="256366925 240042192#0 151495020 308396220 264308374 399250313"/>
    <route id="bg_route17" edges="256366925 240042192#0 151495015"/>
    <route id="bg_route18" edges="256366926#1 256366928#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route19" edges="256366927"/>
    <route id="bg_route20" edges="256366928#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route21" edges="264308374 399250313"/>
    <route id="bg_route22" edges="264308376"/>
    <route id="bg_route23" edges="264308383 4054057 264308376"/>
    <route id="bg_route24" edges="308396219 256366921#0 -24498410#1 256366918 24498409 4054057 264308376"/>
    <route id="bg_route25" edges="38234312 256366927"/>
    <route id="bg_route26" edges="399250313"/>
    <route id="bg_route27" edges="4054057"/>
    <route id="bg_route28" edges="4054057 264308376"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route8" depart="0.1" departLane="0" departPos="22.0" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route9" depart="0.1" departLane="1" departPos="33.5" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route10" depart="0.1" departLane="0" departPos="48.7" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route11" depart="0.1" departLane="0" departPos="169.4" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route12" depart="0.1" departLane="2" departPos="15.7" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route13" depart="0.1" departLane="0" departPos="84.4" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route14" depart="0.1" departLane="0" departPos="17.5" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route15" depart="0.1" departLane="0" departPos="45.1" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route16" depart="0.1" departLane="0" departPos="125.4" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route17" depart="0.1" departLane="1" departPos="154.5" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route18" depart="0.1" departLane="1" departPos="38.4" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="0" departPos="150.1" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="0" departPos="368.2" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="0" departPos="596.5" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="1" departPos="111.8" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route19" depart="0.1" departLane="1" departPos="414.7" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route20" depart="0.1" departLane="2" departPos="44.0" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route4" depart="0.1" departLane="0" departPos="107.0" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route3" depart="0.1" departLane="0" departPos="382.9" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="0" departPos="610.2" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="0" departPos="864.7" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route3" depart="0.1" departLane="0" departPos="1142.5" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="1" departPos="189.8" departSpeed="max"/>
    <vehicle id="bg.23" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="1" departPos="461.7" departSpeed="max"/>
    <vehicle id="bg.24" type="gbmp_bg" route="bg_route4" depart="0.1" departLane="1" departPos="750.1" departSpeed="max"/>
    <vehicle id="bg.25" type="gbmp_bg" route="bg_route4" depart="0.1" departLane="1" departPos="964.3" departSpeed="max"/>
    <vehicle id="bg.26" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="2" departPos="214.3" departSpeed="max"/>
    <vehicle id="bg.27" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="2" departPos="483.2" departSpeed="max"/>
    <vehicle id="bg.28" type="gbmp_bg" route="bg_route6" depart="0.1" departLane="2" departPos="709.9" departSpeed="max"/>
    <vehicle id="bg.29" type="gbmp_bg" route="bg_route4" depart="0.1" departLane="2" departPos="904.8" departSpeed="max"/>
    <vehicle id="bg.30" type="gbmp_bg" route="bg_route5" depart="0.1" departLane="2" departPos="1179.1" departSpeed="max"/>
    <vehicle id="bg.31" type="gbmp_bg" route="bg_route21" depart="0.1" departLane="3" departPos="133.3" departSpeed="max"/>
    <vehicle id="bg.32" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="0" departPos="64.9" departSpeed="max"/>
    <vehicle id="bg.33" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="0" departPos="327.3" departSpeed="max"/>
    <vehicle id="bg.34" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="0" departPos="536.8" departSpeed="max"/>
    <vehicle id="bg.35" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="0" departPos="713.8" departSpeed="max"/>
    <vehicle id="bg.36" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="0" departPos="940.0" departSpeed="max"/>
    <vehicle id="bg.37" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="1" departPos="164.0" departSpeed="max"/>
    <vehicle id="bg.38" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="1" departPos="391.5" departSpeed="max"/>
    <vehicle id="bg.39" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="1" departPos="654.5" departSpeed="max"/>
    <vehicle id="bg.40" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="1" departPos="886.0" departSpeed="max"/>
    <vehicle id="bg.41" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="2" departPos="218.3" departSpeed="max"/>
    <vehicle id="bg.42" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="2" departPos="435.1" departSpeed="max"/>
    <vehicle id="bg.43" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="2" departPos="667.2" departSpeed="max"/>
    <vehicle id="bg.44" type="gbmp_bg" route="bg_route22" depart="0.1" departLane="2" departPos="909.8" departSpeed="max"/>
    <vehicle id="bg.45" type="gbmp_bg" route="bg_route23" depart="0.1" departLane="1" departPos="196.6" departSpeed="max"/>
    <vehicle id="bg.46" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="0" departPos="144.6" departSpeed="max"/>
    <vehicle id="bg.47" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="0" departPos="364.0" departSpeed="max"/>
    <vehicle id="bg.48" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="0" departPos="561.7" departSpeed="max"/>
    <vehicle id="bg.49" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="0" departPos="806.8" departSpeed="max"/>
    <vehicle id="bg.50" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="1" departPos="227.1" departSpeed="max"/>
    <vehicle id="bg.51" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="1" departPos="476.5" departSpeed="max"/>
    <vehicle id="bg.52" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="1" departPos="680.9" departSpeed="max"/>
    <vehicle id="bg.53" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="2" departPos="172.4" departSpeed="max"/>
    <vehicle id="bg.54" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="2" departPos="458.2" departSpeed="max"/>
    <vehicle id="bg.55" type="gbmp_bg" route="bg_route7" depart="0.1" departLane="2" departPos="772.4" departSpeed="max"/>
    <vehicle id="bg.56" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="0" departPos="194.0" departSpeed="max"/>
    <vehicle id="bg.57" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="1" departPos="91.8" departSpeed="max"/>
    <vehicle id="bg.58" type="gbmp_bg" route="bg_route24" depart="0.1" departLane="1" departPos="286.6" departSpeed="max"/>
    <vehicle id="bg.59" type="gbmp_bg" route="bg_route25" depart="0.1" departLane="0" departPos="15.2" departSpeed="max"/>
    <vehicle id="bg.60" type="gbmp_bg" route="bg_route25" depart="0.1" departLane="1" departPos="39.2" departSpeed="max"/>
    <vehicle id="bg.61" type="gbmp_bg" route="bg_route26" depart="0.1" departLane="0" departPos="82.1" departSpeed="max"/>
    <vehicle id="bg.62" type="gbmp_bg" route="bg_route27" depart="0.1" departLane="0" departPos="182.1" departSpeed="max"/>
    <vehicle id="bg.63" type="gbmp_bg" route="bg_route27" depart="0.1" departLane="1" departPos="90.4" departSpeed="max"/>
    <vehicle id="bg.64" type="gbmp_bg" route="bg_route28" depart="0.1" departLane="3" departPos="149.9" departSpeed="max"/>
    <vehicle id="bg.65" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="0" departPos="114.7" departSpeed="max"/>
    <vehicle id="bg.66" type="gbmp_bg" route="bg_route2" depart="0.1" departLane="1" departPos="13.4" departSpeed="max"/>
    <vehicle id="bg.67" type="gbmp_bg" route="bg_route0" depart="21.1" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.68" type="gbmp_bg" route="bg_route0" depart="28.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.69" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.70" type="gbmp_bg" route="bg_route5" depart="58.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.71" type="gbmp_bg" route="bg_route7" depart="81.4" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.72" type="gbmp_bg" route="bg_route4" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
