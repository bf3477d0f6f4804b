"""Imported once by the batch's forkserver (runner.batch._context): loads the compiled planner
(numba's cached machine code, ~0.3 s) there, so every run forked from it starts with it loaded
instead of loading it again."""

from planner.variants import warm_up

warm_up()
