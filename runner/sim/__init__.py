"""Simulation: the only libsumo user (sumo), observations, background traffic, collision checks, the closed loop."""
