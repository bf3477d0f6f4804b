<?xml version="1.0" encoding="UTF-8"?>
<!-- a two-lane motorway with two on-ramps, each joining through an acceleration lane -->
<nodes version="1.20">
    <node id="m0" x="0.00" y="0.00" type="priority"/>
    <node id="m1" x="700.00" y="0.00" type="priority"/>
    <node id="m2" x="950.00" y="0.00" type="priority"/>
    <node id="m3" x="1500.00" y="0.00" type="priority"/>
    <node id="m4" x="1650.00" y="0.00" type="priority"/>
    <node id="m5" x="2100.00" y="0.00" type="dead_end"/>
    <node id="a0" x="300.00" y="-90.00" type="dead_end"/>
    <node id="b0" x="1100.00" y="-80.00" type="dead_end"/>
</nodes>
