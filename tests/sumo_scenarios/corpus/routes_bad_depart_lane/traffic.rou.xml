<routes>
    <route id="main" edges="e0 e1 e2"/>
    <vehicle id="v0" route="main" depart="1" departLane="middle"/>
</routes>
