"""planner/models"""
