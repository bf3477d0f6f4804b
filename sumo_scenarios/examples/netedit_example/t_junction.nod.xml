<?xml version="1.0" encoding="UTF-8"?>
<!-- A T-junction written by hand (netedit: Network mode > create edges writes the same nodes). -->
<nodes>
    <node id="W" x="-300.0" y="0.0" type="priority"/>
    <node id="C" x="0.0" y="0.0" type="priority"/>
    <node id="E" x="300.0" y="0.0" type="priority"/>
    <node id="S" x="0.0" y="-300.0" type="priority"/>
</nodes>
