# Mapping evaluation of the paper (Sec. V-B, Fig. 7): a 6 m straight line, grass on the left,
# textureless ground on the right.
experiment:
  scenario: mapping_eval
  planners: [rsdt]
  seeds: 5          # the paper repeats this simulation five times
