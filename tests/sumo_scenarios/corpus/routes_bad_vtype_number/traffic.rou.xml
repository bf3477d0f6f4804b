<routes>
    <vType id="car" decel="quick"/>
    <route id="main" edges="e0 e1 e2"/>
    <vehicle id="v0" type="car" route="main" depart="2"/>
</routes>
