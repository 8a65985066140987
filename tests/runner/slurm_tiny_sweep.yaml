# A sweep that runs in seconds, for scripts/test_slurm.sh (Slurm job array and GNU parallel
# against a local sweep): mapping_eval, 2 planners x 2 seeds = 4 runs, cut to 2 s simulated.
base: mapping_eval
set:
  experiment.max_time: 2.0
sweep:
  planner.name: [rsdt, iglov]
seeds: [0, 1]
