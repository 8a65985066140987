target_sources(vantage_core PRIVATE status.cpp)
