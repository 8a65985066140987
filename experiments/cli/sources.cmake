# One file per CLI subcommand: target_sources(vantage PRIVATE cli/<name>_command.cpp).
target_sources(vantage PRIVATE cli/table_command.cpp)
target_sources(vantage PRIVATE cli/map_command.cpp)
target_sources(vantage PRIVATE cli/metrics_command.cpp)
target_sources(vantage PRIVATE cli/plan_command.cpp)
target_sources(vantage PRIVATE cli/run_command.cpp)
target_sources(vantage PRIVATE cli/regression_eval_command.cpp)
target_sources(vantage PRIVATE cli/map_eval_command.cpp)
target_sources(vantage PRIVATE cli/export_command.cpp)
