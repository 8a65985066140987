# Ablation: IGLOV's horizon solver x polynomial degree on Sim2.
#   vantage sweep configs/sweeps/solver_degree.yaml --jobs 2 --out results/ablation
#   vantage table results/ablation --layout ablation
base: sim2
sweep:
  planner.name: [iglov]
  solver.name: [gd, ceres-lbfgs, nlopt-lbfgs, sampling]
  polynomial.degree: [4, 6, 8]
seeds: 2
