<?xml version="1.0" encoding="UTF-8"?>
<routes>
    <vType id="car" vClass="passenger"/>
    <route id="r0" edges="e0 e1 side"/>
    <flow id="f0" type="car" route="r9" begin="0" end="60" vehsPerHour="300"/>
    <flow id="f1" type="car" from="e0" to="e2" begin="0" end="60" vehsPerHour="300"/>
</routes>
