# Sim2 of the paper (Sec. V-C, Table II): featureless puddles in rough grass, a tree in the
# centre, ~100 m; all five planners. The embedded default of `vantage run`.
experiment:
  scenario: sim2
  planners: [pas, usv, mst, rsdt, iglov]
