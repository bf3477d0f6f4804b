<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE routes [
  <!ENTITY road "e0 e1 e2">
]>
<routes>
    <route id="main" edges="&road;"/>
    <vehicle id="v0" route="main" depart="0"/>
</routes>
