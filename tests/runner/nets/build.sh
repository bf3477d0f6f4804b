#!/bin/sh
# Rebuild the tiny test networks from their plain XML (SUMO 1.28 netconvert).
cd "$(dirname "$0")"
NETCONVERT="$(python -c 'import sumo; print(sumo.SUMO_HOME)')/bin/netconvert"
"$NETCONVERT" --node-files cross.nod.xml --edge-files cross.edg.xml --no-turnarounds true \
    --output-file cross.net.xml --no-warnings true
# the same junction with a traffic light at C
"$NETCONVERT" --node-files cross.nod.xml --edge-files cross.edg.xml --no-turnarounds true \
    --tls.set C --output-file cross_tls.net.xml --no-warnings true
# one lane with a kink in its shape
"$NETCONVERT" --node-files kink.nod.xml --edge-files kink.edg.xml --output-file kink.net.xml --no-warnings true
