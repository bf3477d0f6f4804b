"""The planner's transition and driver models, each a pure function of frozen parameters.

- transitions: constant-jerk step (the paper's transition matrix), jerk-limited time-optimal
  velocity profile (velocity targets v_d and v_0 = 0, Knierim 2012)
- idm: Intelligent Driver Model (Treiber 2000)
- mobil: MOBIL lane-change decision (Kesting 2007)
- pure_pursuit: Pure Pursuit lateral transition on a kinematic bicycle (Coulter 1992)
"""
