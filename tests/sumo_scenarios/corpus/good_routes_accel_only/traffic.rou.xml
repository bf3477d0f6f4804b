<?xml version="1.0" encoding="UTF-8"?>
<routes>
    <vType id="car" vClass="passenger" accel="2.0" decel="4.0" sigma="0.3" maxSpeed="25"/>
    <route id="main" edges="e0 e1 e2"/>
    <vehicle id="lead" type="car" route="main" depart="0" departLane="1" departPos="60" departSpeed="8"/>
    <flow id="stream" type="car" route="main" begin="0" end="20" period="4" departLane="best" departSpeed="max"/>
</routes>
