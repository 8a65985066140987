target_sources(vantage_core PRIVATE cost_graph.cpp solver.cpp)
