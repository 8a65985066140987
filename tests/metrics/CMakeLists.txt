# Metrics tests: trajectory I/O, association, alignment, APE/RPE against evo's reference
# numbers and properties on the real trajectories in ${VANTAGE_TEST_DATA_DIR}/trajectories.
vantage_add_test(vantage_metrics_tests
  SOURCES trajectory_io_test.cpp association_test.cpp alignment_test.cpp pose_error_test.cpp
  LIBS vantage::core)

# The `vantage ape` / `vantage rpe` CLI end to end: evo's fr1/xyz SE(3) rmse, JSON output and a
# clear failure on bad input.
set(_traj ${VANTAGE_TEST_DATA_DIR}/trajectories)
add_test(NAME metrics_cli_ape_se3
         COMMAND vantage ape tum ${_traj}/freiburg1_xyz-groundtruth.txt
                 ${_traj}/freiburg1_xyz-rgbdslam.txt -a)
set_tests_properties(metrics_cli_ape_se3 PROPERTIES
  PASS_REGULAR_EXPRESSION "rmse\t0\\.013470[^\n]*\n.*matched poses\t785")
add_test(NAME metrics_cli_ape_json
         COMMAND vantage ape tum ${_traj}/freiburg1_xyz-groundtruth.txt
                 ${_traj}/freiburg1_xyz-rgbdslam.txt --json)
set_tests_properties(metrics_cli_ape_json PROPERTIES
  PASS_REGULAR_EXPRESSION "\"matched_poses\": 785.*\"rmse\": 0\\.0200794183785")
add_test(NAME metrics_cli_rpe_runs
         COMMAND vantage rpe kitti ${_traj}/KITTI_00_gt.txt ${_traj}/KITTI_00_ORB.txt
                 --delta 100 --delta-unit m -r angle_deg)
set_tests_properties(metrics_cli_rpe_runs PROPERTIES PASS_REGULAR_EXPRESSION "rmse\t")
add_test(NAME metrics_cli_bad_input_fails
         COMMAND vantage ape kitti ${_traj}/KITTI_00_gt.txt ${_traj}/no_such_file.txt)
set_tests_properties(metrics_cli_bad_input_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME metrics_cli_bad_input_message
         COMMAND vantage ape kitti ${_traj}/KITTI_00_gt.txt ${_traj}/no_such_file.txt)
set_tests_properties(metrics_cli_bad_input_message PROPERTIES
  PASS_REGULAR_EXPRESSION "vantage ape: error: [^\n]*no_such_file\\.txt: no such file")
add_test(NAME metrics_cli_malformed_line_message
         COMMAND vantage ape tum ${_traj}/freiburg1_xyz-groundtruth.txt ${_traj}/KITTI_00_gt.txt)
set_tests_properties(metrics_cli_malformed_line_message PROPERTIES
  PASS_REGULAR_EXPRESSION "KITTI_00_gt\\.txt:1: expected 8 values")
