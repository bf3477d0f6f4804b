<?xml version="1.0" encoding="UTF-8"?>
<!-- A 3-edge straight road (a-b-c-d) with a T branch at c, a bicycle-only spur and an
     isolated edge. Rebuild: netconvert -c tiny.netccfg (see tests/sumo_scenarios/conftest.py). -->
<nodes>
    <node id="a" x="0" y="0"/>
    <node id="b" x="100" y="0"/>
    <node id="c" x="200" y="0"/>
    <node id="d" x="300" y="0"/>
    <node id="t" x="200" y="-100"/>
    <node id="u" x="200" y="100"/>
    <node id="x" x="0" y="200"/>
    <node id="y" x="100" y="200"/>
</nodes>
