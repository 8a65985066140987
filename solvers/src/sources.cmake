# Solver sources (one per solver), listed relative to solvers/.
