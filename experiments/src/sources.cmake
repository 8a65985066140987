# Experiment sources, listed relative to experiments/.
