<?xml version="1.0" encoding="UTF-8"?>
<!-- A four-arm priority junction: main road W-E (2 lanes each way), minor road S-N (1 lane each way). -->
<nodes>
    <node id="C" x="0" y="0" type="priority"/>
    <node id="W" x="-250" y="0" type="priority"/>
    <node id="E" x="250" y="0" type="priority"/>
    <node id="S" x="0" y="-250" type="priority"/>
    <node id="N" x="0" y="250" type="priority"/>
</nodes>
