"""sumo_scenarios"""
