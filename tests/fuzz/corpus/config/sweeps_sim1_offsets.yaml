# Fig. 10 of the paper: APE of every planner on Sim1 at each trajectory offset Δ.
#   vantage sweep configs/sweeps/sim1_offsets.yaml --jobs 2 --out results/sim1
#   vantage table results/sim1 --layout offset
base: sim1
sweep:
  planner.name: [pas, usv, mst, rsdt, iglov]
  experiment.offset: [0.6, 0.3, 0.0, -0.3, -0.6]
seeds: 2
