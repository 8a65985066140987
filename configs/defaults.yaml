# vantage defaults: the schema of every configuration. Later layers (scenario, planner and
# sweep files, --set key=value) may change these values, never add keys. Values are the
# paper's Table I (Wang et al., TMECH 2023) unless a comment says otherwise.

camera:
  width: 640          # image width [px] (Table I)
  height: 480         # image height [px] (Table I)
  fov_h_deg: 69.0     # horizontal field of view [deg] (Table I)
  fov_v_deg: 42.0     # vertical field of view [deg] (Table I)
  max_range: 10.0     # maximum sensor range [m] (Table I)

map:
  resolution: 0.4     # voxel edge length [m] (Table I)

sampling:
  p_min: 2.0            # radius of the innermost sample circle P_min [m] (Table I)
  delta_d: 0.4          # radial distance between circles Δd [m] (Table I)
  n_ap: 10              # anchor points N_AP: circles i = 0..N_AP (Table I)
  n_sp: 18              # sample points per circle N_SP (N_SP+1 points) (Table I)
  delta_theta_deg: 20.0 # angle between samples Δθ [deg] (Table I)

polynomial:
  degree: 6           # polynomial degree n per circle (Table I)

horizon:
  length: 6           # receding-horizon steps L (Table I)
  lambda_info: 1.0    # weight of the information term λ_info (Table I)
  lambda_smo: 0.12    # weight of the smoothness term λ_smo (Table I)
