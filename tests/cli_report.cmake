# CLI tests of `gyrochain report` and the browser test of its HTML.
gyrochain_cli_test(report.adxrs150 0 "^report: .*/report\\.html$"
  ARGS report designs/adxrs150.json --trials 1000 --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/report_adxrs150)
gyrochain_cli_test(report.measured_data 0 "^report: .*/report\\.html$"
  ARGS report designs/adxrs150.json --data tests/data/calibrate_small.csv --trials 1000 --quiet
       --out ${CMAKE_CURRENT_BINARY_DIR}/report_measured)
gyrochain_cli_test(report.bad_data 2 "no such file" NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/report_bad_data
  ARGS report designs/adxrs150.json --data nope.csv --out ${CMAKE_CURRENT_BINARY_DIR}/report_bad_data)
gyrochain_cli_test(report.bad_design 2 "design_negative_cout.json: /external/cout: must be > 0 F" FIXED
  NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/report_bad_design
  ARGS report tests/data/bad/design_negative_cout.json --out ${CMAKE_CURRENT_BINARY_DIR}/report_bad_design)
gyrochain_cli_test(report.bad_trials 2 "--trials: must be in [100, 10000000], got 5" FIXED
  NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/report_bad_trials
  ARGS report designs/adxrs150.json --trials 5 --out ${CMAKE_CURRENT_BINARY_DIR}/report_bad_trials)
gyrochain_cli_test(report.no_out 2 "--out is required" FIXED ARGS report designs/adxrs150.json)

# report.json carries every section and the figures' files exist.
add_test(NAME report.contents
  COMMAND ${CMAKE_COMMAND} -E env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py
          ${CMAKE_CURRENT_BINARY_DIR}/report_adxrs150)
set_tests_properties(report.contents PROPERTIES DEPENDS cli.report.adxrs150)

add_test(NAME report.browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:gyrochain>)
set_tests_properties(report.browser PROPERTIES TIMEOUT 300)
