# Experiment sources, listed relative to experiments/.
target_sources(vantage_experiments PRIVATE src/point_cloud_generator.cpp)
target_sources(vantage_experiments PRIVATE src/planner_factory.cpp)
