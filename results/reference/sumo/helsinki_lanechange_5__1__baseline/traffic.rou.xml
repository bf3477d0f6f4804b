<?xml version="1.0" encoding="UTF-8"?>
<!-- gbmp generated background traffic: scenario helsinki_lanechange_5, seed 1, scale 1 -->
<routes>
    <vType id="gbmp_bg" vClass="passenger" length="5.0" width="1.8" sigma="0.5" speedDev="0.1"/>
    <route id="bg_route0" edges="38156743#0 30259989#0 30471501 24449353"/>
    <route id="bg_route1" edges="28408148#0 22906936#0 30471500#0 45150439#0 28583925#0 30287785#3"/>
    <route id="bg_route2" edges="14472962#0 606105695#0 30259741#0 29690379#0 27265277#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route3" edges="4247505 29690379#0 27265277#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route4" edges="28408148#0 22906936#0 17214423#0 30259987#0 8046423#0 30259803#0 30259989#0 30471501 24449353"/>
    <route id="bg_route5" edges="14472962#0 606105695#0 30259741#0 29690379#0 27265277#0 30259803#0 30259989#0 30471501 24449353"/>
    <route id="bg_route6" edges="4247505 29690379#0 27265277#0 30259803#0 30259989#0 30471501 24449353"/>
    <route id="bg_route7" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 30528384#0 30529424 4236349#0 230989021"/>
    <route id="bg_route8" edges="28408148#0 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 30528384#0 30529424 4236349#0 230989021"/>
    <route id="bg_route9" edges="316509065 51707741#0 30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route10" edges="245187834 27132254#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259989#0 30471501 24449353"/>
    <route id="bg_route11" edges="28408148#0 22906936#0 17214423#0 30259987#0 8046423#0 53355663 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route12" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 15245482#0"/>
    <route id="bg_route13" edges="28408148#0 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 15245482#0"/>
    <route id="bg_route14" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 -217644146#1 -76334538"/>
    <route id="bg_route15" edges="316509065 51707741#0 30259990 28684238 30471502#0 28775417#0 -282019290 29690379#0 27265277#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route16" edges="28408148#0 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 -217644146#1 -76334538"/>
    <route id="bg_route17" edges="-76335031 30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259989#0 30471501 24449353"/>
    <route id="bg_route18" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route19" edges="28408148#0 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route20" edges="316509065 51707741#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 -36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route21" edges="28408148#0 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 -36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route22" edges="42919373#1 217644146#0 30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259989#0 30471501 24449353"/>
    <route id="bg_route23" edges="316509065 51707741#0 30259990 28684238 30471502#0 28775417#0 -282019290 29690379#0 27265277#0 30259803#0 30259989#0 30471501 24449353"/>
    <route id="bg_route24" edges="245187834 27132254#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259989#0 30259987#0 8046423#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route25" edges="194850767#2 166564262 28903078 37137191#0 38156742 38156743#0 30259989#0 30471501 24449353"/>
    <route id="bg_route26" edges="245187834 27132254#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route27" edges="-76335031 30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route28" edges="42919373#1 217644146#0 30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259989#0 30259987#0 8046423#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route29" edges="14472962#0 606105695#0 30259741#0 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 30528384#0 30529424 4236349#0 230989021"/>
    <route id="bg_route30" edges="42919373#1 217644146#0 30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route31" edges="4247505 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 30528384#0 30529424 4236349#0 230989021"/>
    <route id="bg_route32" edges="194850767#2 166564262 28903078 37137191#0 38156742 38156743#0 30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route33" edges="14472962#0 606105695#0 30259741#0 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 15245482#0"/>
    <route id="bg_route34" edges="4247505 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 15245482#0"/>
    <route id="bg_route35" edges="14472962#0 606105695#0 30259741#0 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 -217644146#1 -76334538"/>
    <route id="bg_route36" edges="4247505 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 -217644146#1 -76334538"/>
    <route id="bg_route37" edges="14472962#0 606105695#0 30259741#0 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route38" edges="14472962#0 606105695#0 30259741#0 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 -36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route39" edges="4247505 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route40" edges="4247505 29690379#0 27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 -36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route41" edges="-282019290 29690379#0 27265277#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route42" edges="-36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route43" edges="-36729010#0"/>
    <route id="bg_route44" edges="-76334538"/>
    <route id="bg_route45" edges="-80727852#1 -36729010#0"/>
    <route id="bg_route46" edges="15245482#0"/>
    <route id="bg_route47" edges="166564262 28903078 37137191#0 38156742 38156743#0 30259989#0 30471501 24449353"/>
    <route id="bg_route48" edges="217189186#0 30528384#0 30529424 4236349#0 230989021"/>
    <route id="bg_route49" edges="230989021"/>
    <route id="bg_route50" edges="24449353"/>
    <route id="bg_route51" edges="25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 -36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route52" edges="25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 -217644146#1 -76334538"/>
    <route id="bg_route53" edges="27265277#0 30259803#0 30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 -36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route54" edges="28583925#0 30287785#3"/>
    <route id="bg_route55" edges="29690379#0 27265277#0 30259803#0 30259989#0 30471501 24449353"/>
    <route id="bg_route56" edges="30259987#0 8046423#0 53355663 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route57" edges="30259987#0 8046423#0 30259803#0 30259989#0 30471501 24449353"/>
    <route id="bg_route58" edges="30259989#0 30471501 26428941#0 28920739 -28920739 22906936#0 30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 36726223#1 -217644146#1 -76334538"/>
    <route id="bg_route59" edges="30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route60" edges="30471500#0 45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 -36726223#0 -80727852#1 -36729010#0"/>
    <route id="bg_route61" edges="30471501 24449353"/>
    <route id="bg_route62" edges="30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route63" edges="30955822#0 77615981 30260455#0 37137191#0 38156742 38156743#0 30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route64" edges="316713565 36729010#1 36726221"/>
    <route id="bg_route65" edges="36726223#1 -217644146#1 -76334538"/>
    <route id="bg_route66" edges="36729010#1 36726221"/>
    <route id="bg_route67" edges="38156743#0 30259989#0 30259987#0 8046423#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route68" edges="4247500#0"/>
    <route id="bg_route69" edges="45150439#0 25522290#0 217189185#0 217189186#0 122964118#0 211958287#0 62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route70" edges="51707741#0 30259990 28684238 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <route id="bg_route71" edges="62212736#2 36729011#1 316713565 36729010#1 36726221"/>
    <route id="bg_route72" edges="77615981 30260455#0 37137191#0 38156742 38156743#0 30259989#0 30259987#0 8046423#0 30259803#0 28583925#0 30287785#3"/>
    <route id="bg_route73" edges="8046423#0 53355663 30471502#0 30259739#0 369151175#0 -36730363 4247500#0"/>
    <vehicle id="bg.0" type="gbmp_bg" route="bg_route41" depart="0.1" departLane="0" departPos="9.4" departSpeed="max"/>
    <vehicle id="bg.1" type="gbmp_bg" route="bg_route42" depart="0.1" departLane="0" departPos="39.0" departSpeed="max"/>
    <vehicle id="bg.2" type="gbmp_bg" route="bg_route43" depart="0.1" departLane="0" departPos="74.1" departSpeed="max"/>
    <vehicle id="bg.3" type="gbmp_bg" route="bg_route44" depart="0.1" departLane="0" departPos="27.4" departSpeed="max"/>
    <vehicle id="bg.4" type="gbmp_bg" route="bg_route17" depart="0.1" departLane="0" departPos="26.4" departSpeed="max"/>
    <vehicle id="bg.5" type="gbmp_bg" route="bg_route45" depart="0.1" departLane="0" departPos="54.7" departSpeed="max"/>
    <vehicle id="bg.6" type="gbmp_bg" route="bg_route35" depart="0.1" departLane="0" departPos="17.5" departSpeed="max"/>
    <vehicle id="bg.7" type="gbmp_bg" route="bg_route46" depart="0.1" departLane="0" departPos="14.4" departSpeed="max"/>
    <vehicle id="bg.8" type="gbmp_bg" route="bg_route47" depart="0.1" departLane="0" departPos="121.0" departSpeed="max"/>
    <vehicle id="bg.9" type="gbmp_bg" route="bg_route32" depart="0.1" departLane="0" departPos="115.5" departSpeed="max"/>
    <vehicle id="bg.10" type="gbmp_bg" route="bg_route32" depart="0.1" departLane="1" departPos="112.2" departSpeed="max"/>
    <vehicle id="bg.11" type="gbmp_bg" route="bg_route48" depart="0.1" departLane="1" departPos="46.0" departSpeed="max"/>
    <vehicle id="bg.12" type="gbmp_bg" route="bg_route49" depart="0.1" departLane="0" departPos="6.0" departSpeed="max"/>
    <vehicle id="bg.13" type="gbmp_bg" route="bg_route50" depart="0.1" departLane="1" departPos="55.8" departSpeed="max"/>
    <vehicle id="bg.14" type="gbmp_bg" route="bg_route51" depart="0.1" departLane="0" departPos="109.6" departSpeed="max"/>
    <vehicle id="bg.15" type="gbmp_bg" route="bg_route52" depart="0.1" departLane="1" departPos="121.4" departSpeed="max"/>
    <vehicle id="bg.16" type="gbmp_bg" route="bg_route53" depart="0.1" departLane="0" departPos="20.9" departSpeed="max"/>
    <vehicle id="bg.17" type="gbmp_bg" route="bg_route54" depart="0.1" departLane="0" departPos="50.0" departSpeed="max"/>
    <vehicle id="bg.18" type="gbmp_bg" route="bg_route54" depart="0.1" departLane="0" departPos="122.6" departSpeed="max"/>
    <vehicle id="bg.19" type="gbmp_bg" route="bg_route55" depart="0.1" departLane="1" departPos="85.3" departSpeed="max"/>
    <vehicle id="bg.20" type="gbmp_bg" route="bg_route56" depart="0.1" departLane="0" departPos="36.8" departSpeed="max"/>
    <vehicle id="bg.21" type="gbmp_bg" route="bg_route57" depart="0.1" departLane="1" departPos="54.6" departSpeed="max"/>
    <vehicle id="bg.22" type="gbmp_bg" route="bg_route58" depart="0.1" departLane="0" departPos="56.0" departSpeed="max"/>
    <vehicle id="bg.23" type="gbmp_bg" route="bg_route58" depart="0.1" departLane="1" departPos="60.3" departSpeed="max"/>
    <vehicle id="bg.24" type="gbmp_bg" route="bg_route59" depart="0.1" departLane="0" departPos="22.3" departSpeed="max"/>
    <vehicle id="bg.25" type="gbmp_bg" route="bg_route60" depart="0.1" departLane="1" departPos="10.3" departSpeed="max"/>
    <vehicle id="bg.26" type="gbmp_bg" route="bg_route61" depart="0.1" departLane="1" departPos="36.2" departSpeed="max"/>
    <vehicle id="bg.27" type="gbmp_bg" route="bg_route62" depart="0.1" departLane="1" departPos="79.4" departSpeed="max"/>
    <vehicle id="bg.28" type="gbmp_bg" route="bg_route63" depart="0.1" departLane="0" departPos="63.6" departSpeed="max"/>
    <vehicle id="bg.29" type="gbmp_bg" route="bg_route64" depart="0.1" departLane="0" departPos="29.4" departSpeed="max"/>
    <vehicle id="bg.30" type="gbmp_bg" route="bg_route65" depart="0.1" departLane="0" departPos="39.8" departSpeed="max"/>
    <vehicle id="bg.31" type="gbmp_bg" route="bg_route66" depart="0.1" departLane="0" departPos="12.5" departSpeed="max"/>
    <vehicle id="bg.32" type="gbmp_bg" route="bg_route67" depart="0.1" departLane="0" departPos="73.6" departSpeed="max"/>
    <vehicle id="bg.33" type="gbmp_bg" route="bg_route0" depart="0.1" departLane="1" departPos="95.9" departSpeed="max"/>
    <vehicle id="bg.34" type="gbmp_bg" route="bg_route68" depart="0.1" departLane="0" departPos="92.9" departSpeed="max"/>
    <vehicle id="bg.35" type="gbmp_bg" route="bg_route34" depart="0.1" departLane="0" departPos="13.8" departSpeed="max"/>
    <vehicle id="bg.36" type="gbmp_bg" route="bg_route30" depart="0.1" departLane="0" departPos="5.1" departSpeed="max"/>
    <vehicle id="bg.37" type="gbmp_bg" route="bg_route28" depart="0.1" departLane="0" departPos="87.8" departSpeed="max"/>
    <vehicle id="bg.38" type="gbmp_bg" route="bg_route69" depart="0.1" departLane="1" departPos="18.4" departSpeed="max"/>
    <vehicle id="bg.39" type="gbmp_bg" route="bg_route70" depart="0.1" departLane="0" departPos="74.8" departSpeed="max"/>
    <vehicle id="bg.40" type="gbmp_bg" route="bg_route71" depart="0.1" departLane="0" departPos="40.5" departSpeed="max"/>
    <vehicle id="bg.41" type="gbmp_bg" route="bg_route72" depart="0.1" departLane="0" departPos="24.1" departSpeed="max"/>
    <vehicle id="bg.42" type="gbmp_bg" route="bg_route73" depart="0.1" departLane="0" departPos="17.9" departSpeed="max"/>
    <vehicle id="bg.43" type="gbmp_bg" route="bg_route0" depart="21.1" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.44" type="gbmp_bg" route="bg_route0" depart="28.5" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.45" type="gbmp_bg" route="bg_route0" depart="43.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.46" type="gbmp_bg" route="bg_route26" depart="58.7" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.47" type="gbmp_bg" route="bg_route35" depart="81.4" departLane="best" departPos="base" departSpeed="max"/>
    <vehicle id="bg.48" type="gbmp_bg" route="bg_route18" depart="95.3" departLane="best" departPos="base" departSpeed="max"/>
</routes>
