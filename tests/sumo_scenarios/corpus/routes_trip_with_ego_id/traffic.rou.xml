<routes>
    <trip id="ego" from="e0" to="e2" depart="3"/>
</routes>
