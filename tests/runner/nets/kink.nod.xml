<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="A" x="0.0" y="0.0" type="priority"/>
    <node id="B" x="290.0" y="50.0" type="priority"/>
</nodes>
