"""Simulation: the only SUMO user (sumo: libsumo, or TraCI for sumo-gui), observations, background
traffic, collision checks, the trace's sidecars, SUMO's ssm device, the closed loop."""
