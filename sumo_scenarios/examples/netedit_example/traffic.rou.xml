<?xml version="1.0" encoding="UTF-8"?>
<!-- Background traffic as netedit's demand mode saves it (Demand > Route / Flow, then File > Demand
     elements > Save demand elements): a vehicle type, two routes on the main road and two flows.
     The ego turns left from the side road (S2C) into C2W and has to find a gap in both. -->
<routes>
    <vType id="car" vClass="passenger" accel="2.6" decel="4.5" sigma="0.5" length="4.5" minGap="2.5" maxSpeed="13.89"/>
    <route id="east_to_west" edges="E2C C2W"/>
    <route id="west_to_east" edges="W2C C2E"/>
    <flow id="ew" type="car" route="east_to_west" begin="0" end="120" vehsPerHour="250" departLane="best" departSpeed="max"/>
    <flow id="we" type="car" route="west_to_east" begin="0" end="120" vehsPerHour="250" departLane="best" departSpeed="max"/>
</routes>
