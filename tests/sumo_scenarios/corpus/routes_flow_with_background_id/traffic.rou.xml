<routes>
    <flow id="bg" from="e0" to="e2" begin="0" end="10" number="3"/>
</routes>
