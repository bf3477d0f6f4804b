"""The planner-only benchmark on recorded and generated planning problems (no SUMO)."""
