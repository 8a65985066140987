vantage_add_test(vantage_runner_tests
  SOURCES config_test.cpp results_test.cpp embedded_test.cpp experiment_test.cpp
          closed_loop_test.cpp regression_eval_test.cpp map_eval_test.cpp export_test.cpp
          sweep_hardening_test.cpp slam_check_test.cpp match_audit_test.cpp table_test.cpp options_catalog_test.cpp
  LIBS vantage::experiments)

# Issue 16, the runner's command line: duplicate run ids, an empty --out, errors in a sweep
# file's set: named by file and line. Each wrapper prints "exit=<code>".
set(_work ${CMAKE_CURRENT_BINARY_DIR}/cli_hardening)
file(MAKE_DIRECTORY ${_work}/empty_out)
add_test(NAME run_cli_duplicate_planners
         COMMAND sh -c "\"$0\" run mapping_eval --planners iglov,iglov --seeds 1 --out \"$1/dup\"; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(run_cli_duplicate_planners PROPERTIES
  PASS_REGULAR_EXPRESSION "appears twice \\(a planner or seed listed twice\\?\\)\nexit=2")
add_test(NAME run_cli_empty_out_writes_nothing
         COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && cd \"$1\" && \"$0\" run mapping_eval --planners rsdt --seeds 1 --out ''; echo exit=$?; ls -A; echo end"
                 $<TARGET_FILE:vantage> ${_work}/empty_out)
set_tests_properties(run_cli_empty_out_writes_nothing PROPERTIES
  PASS_REGULAR_EXPRESSION "--out must name a folder \\(got ''\\)\nexit=2\nend")
add_test(NAME sweep_cli_set_error_names_file_and_line
         COMMAND sh -c "printf 'base: mapping_eval\\nset:\\n  experiment.nope: 1\\nsweep:\\n  planner.name: [rsdt]\\n' > \"$1/bad_set.yaml\"; \"$0\" sweep \"$1/bad_set.yaml\" --out \"$1/bad_set\"; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(sweep_cli_set_error_names_file_and_line PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_set\\.yaml:3: key 'set': [^\n]*experiment\\.nope[^\n]*\nexit=2")
# Allocation failures (not under ASan, whose shadow memory does not fit a small address space):
# - in a run (5 cm voxels under a 120 MB limit): RunSweep reports it, writes no record
#   (a rerun retries) and the command fails, instead of std::terminate on a worker (exit 134);
# - in the main thread (a 3-million-point map under 400 MB): the top-level handler in main.cpp
#   prints a message and exits 3 instead of an uncaught std::bad_alloc.
if(NOT VANTAGE_SANITIZE)
  add_test(NAME run_cli_out_of_memory_is_a_message
           COMMAND sh -c "rm -rf \"$1/oom\"; ulimit -v 120000; \"$0\" run mapping_eval --planners iglov --seeds 1 --set map.resolution=0.05 --out \"$1/oom\"; echo exit=$?; ls \"$1/oom/runs\" | wc -l"
                   $<TARGET_FILE:vantage> ${_work})
  set_tests_properties(run_cli_out_of_memory_is_a_message PROPERTIES
    PASS_REGULAR_EXPRESSION "out of memory during the run \\(no record written; rerun to retry it\\)\nexit=1\n0\n")
  add_test(NAME plan_cli_out_of_memory_top_level_handler
           COMMAND sh -c "awk 'BEGIN{for(i=0;i<3000000;i++) printf \"%d,%d,%d\\n\", i%1000, int(i/1000)%1000, int(i/1000000)}' > \"$1/big.csv\"; (ulimit -v 400000; \"$0\" plan --map \"$1/big.csv\" --trajectory \"$2\" > /dev/null); echo exit=$?; rm -f \"$1/big.csv\""
                   $<TARGET_FILE:vantage> ${_work} ${PROJECT_SOURCE_DIR}/tests/planning/data/cli_base.tum)
  set_tests_properties(plan_cli_out_of_memory_top_level_handler PROPERTIES
    PASS_REGULAR_EXPRESSION "vantage: error: out of memory[^\n]*\nexit=3")
endif()
# vantage table never pools two configurations into one cell (issue 16 item 10, issue 17): two
# mapping_eval runs of rsdt with different --set experiment.max_time are split into two groups
# by the differing key (--no-split refuses, naming it); a metric no run has is an error that
# lists the valid names (item 17).
add_test(NAME table_cli_splits_differing_set_values
         COMMAND sh -c "rm -rf \"$1/pool\"; for t in 0.4 0.6; do \"$0\" run mapping_eval --planners rsdt --seeds 1 --set experiment.max_time=$t --out \"$1/pool\" >/dev/null 2>&1 || exit 9; done; \"$0\" table \"$1/pool\"; echo exit=$?; \"$0\" table \"$1/pool\" --no-split; echo exit=$?; \"$0\" table \"$1/pool\" --layout custom --group-by planner.name --metrics nope; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(table_cli_splits_differing_set_values PROPERTIES
  PASS_REGULAR_EXPRESSION "Scenario mapping_eval, offset 0\\.0 m; 2 runs, 1 seed\\.\nGrouped by planner\\.name; split by experiment\\.max_time [^\n]*\n[^\n]*\n[^\n]*\n\n\\|  \\| rsdt, experiment\\.max_time=0\\.4 \\| rsdt, experiment\\.max_time=0\\.6 \\|\n[^\n]*\n\\| ok / runs \\| 1 / 1 \\| 1 / 1 \\|\n[^\n]*\n[^\n]*\nexit=0\n[^\n]*differ in config \\([0-9a-f]+ vs [0-9a-f]+\\), experiment\\.max_time \\(0\\.4 vs 0\\.6\\)[^\n]*\nexit=1\nvantage table: no run has the metric 'nope' \\(metrics of these runs: ape_max, [^\n]*yaw_command_step_rms_rad\\)\nexit=1")
# --metrics lists the valid names in --help; every default is shown.
add_test(NAME table_cli_help_lists_metrics
         COMMAND vantage table --help)
set_tests_properties(table_cli_help_lists_metrics PROPERTIES
  PASS_REGULAR_EXPRESSION "ape_rmse: APE RMSE[^\n]*\n.*planning_time_mean_ms: .*--precision[^\n]*=3")

# The sweep machinery alone (sweep, results, table + Status), for the ThreadSanitizer build:
# scripts/run_tests.sh configures build/tsan with -DVANTAGE_TSAN=ON and builds only this
# target (RunSweep's worker threads, concurrent record writes), without the framework.
add_library(vantage_sweep_core STATIC EXCLUDE_FROM_ALL
  ${PROJECT_SOURCE_DIR}/experiments/src/sweep.cpp ${PROJECT_SOURCE_DIR}/experiments/src/results.cpp
  ${PROJECT_SOURCE_DIR}/experiments/src/table.cpp ${PROJECT_SOURCE_DIR}/experiments/src/config/yaml_load.cpp
  ${PROJECT_SOURCE_DIR}/core/src/common/status.cpp)
vantage_target_options(vantage_sweep_core)
target_include_directories(vantage_sweep_core PUBLIC ${PROJECT_SOURCE_DIR}/core/include
                           ${PROJECT_SOURCE_DIR}/experiments/include)
target_link_libraries(vantage_sweep_core PUBLIC yaml-cpp nlohmann_json::nlohmann_json)
add_executable(vantage_sweep_tests EXCLUDE_FROM_ALL results_test.cpp sweep_hardening_test.cpp)
vantage_target_options(vantage_sweep_tests)
target_link_libraries(vantage_sweep_tests PRIVATE vantage_sweep_core GTest::gtest_main)
# --set planner.name=... is not silently replaced, an empty planner list is an error (item 7, 17).
add_test(NAME run_cli_set_planner_name_rejected
         COMMAND sh -c "\"$0\" run mapping_eval --set planner.name=nope --out \"$1/pn\"; echo exit=$?; \"$0\" run mapping_eval --set 'experiment.planners=[]' --out \"$1/pn\"; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(run_cli_set_planner_name_rejected PROPERTIES
  PASS_REGULAR_EXPRESSION "--set planner\\.name=nope: vantage run takes the planners from --planners[^\n]*\nexit=2\nvantage run: no planners to run[^\n]*\nexit=2")
# A bad key or value on a sweep axis names the sweep file and line (item 9).
add_test(NAME sweep_cli_axis_error_names_file_and_line
         COMMAND sh -c "printf 'base: mapping_eval\\nsweep:\\n  planner.name: [rsdt]\\n  horizon.lenght: [4, 6]\\n' > \"$1/bad_axis.yaml\"; \"$0\" sweep \"$1/bad_axis.yaml\" --out \"$1/bad_axis\"; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(sweep_cli_axis_error_names_file_and_line PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_axis\\.yaml:4: key 'sweep\\.horizon\\.lenght': [^\n]*horizon\\.lenght[^\n]*\nexit=2")

# vantage slam-check end to end: the table header and a bad case name.
add_test(NAME slam_check_cli_runs
         COMMAND vantage slam-check --length 12 --segment 5 --cases forward)
set_tests_properties(slam_check_cli_runs PROPERTIES
  PASS_REGULAR_EXPRESSION "case\tframes\ttracked[^\n]*\nforward\t181\t")
add_test(NAME slam_check_cli_bad_case
         COMMAND sh -c "\"$0\" slam-check --cases sideways; echo exit=$?" $<TARGET_FILE:vantage>)
set_tests_properties(slam_check_cli_bad_case PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown case 'sideways'[^\n]*\nexit=2")
# --frames-csv: one row per frame after the header (46 frames over 3 m at 15 Hz), and a file
# that cannot be written is named, exit 1.
add_test(NAME slam_check_cli_frames_csv
         COMMAND sh -c "\"$0\" slam-check --length 3 --segment 1.5 --cases forward --frames-csv \"$1/frames.csv\" >/dev/null; echo exit=$?; head -2 \"$1/frames.csv\"; wc -l < \"$1/frames.csv\"; \"$0\" slam-check --length 3 --segment 1.5 --cases forward --frames-csv \"$1/frames.csv/f.csv\" >/dev/null; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(slam_check_cli_frames_csv PROPERTIES
  PASS_REGULAR_EXPRESSION "exit=0\nbackend,case,frame,time,distance,tracked,features,with_depth,inliers,associations,judged,wrong,[^\n]*water_share\nfeatures,forward,0,0.0000,0.0000,1,[^\n]*\n47\n[^\n]*--frames-csv [^\n]*frames.csv/f.csv: [^\n]*\nexit=1")
# The sensing check: both backends side by side, then the ratio line.
add_test(NAME slam_check_cli_backends
         COMMAND vantage slam-check --backends features,images --length 3 --segment 1.5
                 --cases forward)
set_tests_properties(slam_check_cli_backends PROPERTIES
  PASS_REGULAR_EXPRESSION "case\tbackend\tframes[^\n]*\nforward\tfeatures\t[^\n]*\nforward\timages\t[^\n]*\n\ncase\tratio\tfeatures\tinliers\nforward\timages/features\t")
# Progress (issue 17): in a log (stderr not a terminal) one line per finished run with the ETA
# and no carriage returns; on a terminal (script(1) provides one) the redrawn progress line
# with runs done / total and frames/s.
add_test(NAME run_cli_progress_log_lines
         COMMAND sh -c "rm -rf \"$1/progress\"; \"$0\" run mapping_eval --planners rsdt --seeds 2 --set experiment.max_time=0.4 --out \"$1/progress\" 2>\"$1/progress.err\" >/dev/null; echo exit=$?; tr '\\r' R < \"$1/progress.err\""
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(run_cli_progress_log_lines PROPERTIES
  PASS_REGULAR_EXPRESSION "exit=0\n2 runs on 1 job[^\nR]*\n\\[1/2\\] [^\nR]*: ok \\([0-9.]+ s\\), ETA [0-9]+ s\n\\[2/2\\] [^\nR]*: ok \\([0-9.]+ s\\)\n")
find_program(VANTAGE_SCRIPT_PROGRAM script)
if(VANTAGE_SCRIPT_PROGRAM)
  add_test(NAME run_cli_progress_terminal_line
           COMMAND ${VANTAGE_SCRIPT_PROGRAM} -qec "rm -rf '${_work}/progress_tty'; '$<TARGET_FILE:vantage>' run mapping_eval --planners rsdt --seeds 2 --set experiment.max_time=0.4 --out '${_work}/progress_tty' >/dev/null" /dev/null)
  set_tests_properties(run_cli_progress_terminal_line PROPERTIES
    PASS_REGULAR_EXPRESSION "\r\\[2/2 runs, 0 running, 0 failed or lost\\] [0-9]+ frames/s, [0-9]+ s, ETA 0 s")
endif()
# --help shows the defaults (issue 17): --jobs, --out, and the config defaults of --seeds.
add_test(NAME run_cli_help_shows_defaults COMMAND vantage run --help)
set_tests_properties(run_cli_help_shows_defaults PROPERTIES
  PASS_REGULAR_EXPRESSION "--seeds INT:INT in \\[1 - 100000\\]\n[^\n]*default: experiment\\.seeds, 5\\)\n  --jobs INT:INT in \\[1 - 256\\]=1\n[^\n]*\n  --out TEXT=results/run")
add_test(NAME plan_cli_help_lists_planner_options COMMAND vantage plan --help)
set_tests_properties(plan_cli_help_lists_planner_options PROPERTIES
  PASS_REGULAR_EXPRESSION "Planner options \\(--set key=value[^\n]*\n.*  iglov: planner\\.preset \\(paper\\|release\\|release_fixed\\),.*polynomial\\.degree,.*polynomial\\.fit \\(qr\\|normal\\)")
# A sweep file's set: keys are run parameters too (issue 17): usable in --group-by.
add_test(NAME sweep_cli_set_keys_are_run_parameters
         COMMAND sh -c "rm -rf \"$1/sweep_params\"; printf 'base: mapping_eval\\nset:\\n  experiment.max_time: 0.4\\nsweep:\\n  planner.name: [rsdt]\\nseeds: [0, 1]\\n' > \"$1/sweep_params.yaml\"; \"$0\" sweep \"$1/sweep_params.yaml\" --out \"$1/sweep_params\" >/dev/null 2>&1 || exit 9; \"$0\" table \"$1/sweep_params\" --layout custom --group-by experiment.max_time --metrics frames; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(sweep_cli_set_keys_are_run_parameters PROPERTIES
  PASS_REGULAR_EXPRESSION "\n\\| experiment\\.max_time \\| ok / runs \\| frames \\|\n[^\n]*\n\\| 0\\.4 \\| 2 / 2 \\| [0-9]+ ± 0 \\|\nexit=0")

# scripts/reproduce_paper.sh --parts: an unknown part is refused before anything runs, and the
# report says which experiments were not run.
add_test(NAME reproduce_paper_bad_part
         COMMAND sh -c "VANTAGE_BIN=\"$0\" bash \"$1\"/scripts/reproduce_paper.sh --skip-build --parts sim2,sim3 --out \"$2\"; echo exit=$?"
                 $<TARGET_FILE:vantage> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reproduce_bad_part)
set_tests_properties(reproduce_paper_bad_part PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown part 'sim3'[^\n]*\nexit=2")
add_test(NAME make_report_names_parts_not_run
         COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && /usr/bin/python3 \"$0\"/scripts/make_report.py \"$1\" --parts sim2,regression && cat \"$1\"/REPORT.md"
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_parts)
set_tests_properties(make_report_names_parts_not_run PROPERTIES
  PASS_REGULAR_EXPRESSION "Not run in this reproduction[^\n]*: sim1, mapping, mapping_variants, ablation, variants, worlds, map_layers, bench;"
  FAIL_REGULAR_EXPRESSION "Traceback")

# Size-driving keys are range-checked before anything runs (issue 16 item 3): the error names
# the key, where it was set and the allowed range, even for a planner that does not use it.
add_test(NAME run_cli_size_keys_out_of_range
         COMMAND sh -c "for kv in horizon.length=10000 sampling.n_sp=100000 map.resolution=0.01; do \"$0\" run mapping_eval --planners rsdt --seeds 1 --set $kv --out \"$1/range\"; echo exit=$?; done; ls \"$1/range\" 2>/dev/null | wc -l"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(run_cli_size_keys_out_of_range PROPERTIES
  PASS_REGULAR_EXPRESSION "--set: key 'horizon\\.length': 10000 is out of range \\[1, 100\\]\nexit=2\n[^\n]*--set: key 'sampling\\.n_sp': 100000 is out of range \\[2, 1000\\]\nexit=2\n[^\n]*--set: key 'map\\.resolution': 0\\.01 is out of range \\[0\\.05, 100\\]\nexit=2\n0\n")

# A key repeated in a sweep file or a scenario file is an error naming file, line and key
# (issue 16 item 8; yaml-cpp alone keeps both and one silently wins).
add_test(NAME sweep_cli_repeated_key_names_file_and_line
         COMMAND sh -c "printf 'base: mapping_eval\\nsweep:\\n  planner.name: [rsdt]\\nbase: sim2\\n' > \"$1/dup_key.yaml\"; \"$0\" sweep \"$1/dup_key.yaml\" --out \"$1/dup_key\"; echo exit=$?; printf 'horizon:\\n  length: 4\\n  length: 8\\n' > \"$1/dup_scenario.yaml\"; \"$0\" run \"$1/dup_scenario.yaml\" --planners rsdt --seeds 1 --out \"$1/dup_key\"; echo exit=$?"
                 $<TARGET_FILE:vantage> ${_work})
set_tests_properties(sweep_cli_repeated_key_names_file_and_line PROPERTIES
  PASS_REGULAR_EXPRESSION "dup_key\\.yaml:4: key 'base' is repeated \\(first at line 1\\)\nexit=2\n[^\n]*dup_scenario\\.yaml:3: key 'horizon\\.length' is repeated \\(first at line 2\\)\nexit=2")
# Relative paths inside a scenario and a sweep file resolve against that file's directory, and
# an edited world is recomputed, not reported "already done" (issue 16 item 13).
add_test(NAME sweep_cli_paths_and_world_content
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/stale_world_test.sh $<TARGET_FILE:vantage>
                 ${_work}/stale ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_cli_paths_and_world_content PROPERTIES
  PASS_REGULAR_EXPRESSION "first: 1 runs finished[^\n]* 0 already done[^\n]*\nagain: 0 runs finished[^\n]* 1 already done[^\n]*\nedited: 1 runs finished[^\n]* 0 already done[^\n]*\nset: 1 runs finished[^\n]*\ncwd: [^\n]*key 'experiment\\.scenario': 'worlds/w\\.yaml' is neither a file[^\n]*\nrecords: 2\n")
# Two `vantage sweep` processes on one --out share the work through claim files: every run id
# recorded once, the two counts of computed runs add up to the 8 runs, both did some
# (issue 16 item 17).
add_test(NAME sweep_cli_concurrent_sweeps_share_the_work
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/concurrent_sweep_test.sh $<TARGET_FILE:vantage>
                 ${_work}/concurrent)
set_tests_properties(sweep_cli_concurrent_sweeps_share_the_work PROPERTIES
  PASS_REGULAR_EXPRESSION "exit: 0 0\nfinished: [0-9]+\\+[0-9]+ = 8\nshared: yes\nrecords: 8\nids: 8\nclaims: 0\n")

# The ablation layout carries issue 15's yaw columns (mean |yaw|, share behind, RMS step).
add_test(NAME table_cli_ablation_layout_has_yaw_columns
         COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && printf 'base: sim2\\nsweep:\\n  planner.name: [iglov]\\n  solver.name: [gd]\\n  polynomial.degree: [4, 6]\\nseeds: 1\\n' > \"$1/abl.yaml\" && \"$0\" sweep \"$1/abl.yaml\" --set experiment.max_time=2 --out \"$1/out\" > /dev/null && \"$0\" table \"$1/out\" --layout ablation"
                 $<TARGET_FILE:vantage> ${_work}/ablation_layout)
set_tests_properties(table_cli_ablation_layout_has_yaw_columns PROPERTIES
  PASS_REGULAR_EXPRESSION "\\| mean abs\\(yaw\\) \\(rad\\) \\| abs\\(yaw\\) > pi/2 share \\| yaw step RMS \\(rad\\) \\|\n[^\n]*\n\\| gd, 4 \\| 1 / 1 \\|[^\n]*\n\\| gd, 6 \\| 1 / 1 \\|")
# docs/configs.md's options reference is generated from the declarations (issue 13).
add_test(NAME options_reference_is_current
         COMMAND ${CMAKE_COMMAND} -DVANTAGE=$<TARGET_FILE:vantage>
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/configs.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/options_reference_test.cmake)
# The same for the world-file keys of docs/simulation.md (`vantage options --markdown --world`).
add_test(NAME world_reference_is_current
         COMMAND ${CMAKE_COMMAND} -DVANTAGE=$<TARGET_FILE:vantage>
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/simulation.md "-DMARKER=world reference"
                 -DEXTRA_ARG=--world
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/options_reference_test.cmake)

# scripts/compare_results.py (the before/after check of a refactoring): formatting and timings
# are no difference, a changed value is.
add_test(NAME compare_results_script
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_results_test.sh
                 ${PROJECT_SOURCE_DIR}/scripts/compare_results.py)

# Provenance: the binary names the commit it was built from (regenerated at every build, not
# only at configure time; "-dirty" with uncommitted changes). Outside a git checkout: unknown.
add_test(NAME version_names_the_built_commit
         COMMAND sh -c "if ! sha=$(git -C \"$1\" rev-parse --short=12 HEAD 2>/dev/null); then echo unknown-ok; exit 0; fi; v=$(\"$0\" version) || exit 1; case \"$v\" in *\"(git $sha)\"*|*\"(git $sha-dirty)\"*) echo match;; *) echo \"mismatch: $v vs $sha\"; exit 1;; esac"
                 $<TARGET_FILE:vantage> ${PROJECT_SOURCE_DIR})
