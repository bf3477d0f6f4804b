<routes>
    <vType id="slow" maxSpeed="12"/>
    <route id="main" edges="e0 e1 e2"/>
    <vehicle id="v0" type="slow" route="main" depart="0" departSpeed="19.5"/>
</routes>
