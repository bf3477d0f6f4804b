<routes>
    <vType id="car" laneChangeModel="LC1999"/>
    <route id="main" edges="e0 e1 e2"/>
    <vehicle id="v0" type="car" route="main" depart="0"/>
</routes>
