# One unit family per quantity across commands (issue 13 item 8): no command's JSON has a key in
# V per (deg/s), and range's two nulls have two names.
add_test(NAME json.units
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_json_units.py $<TARGET_FILE:gyrochain>
          ${CMAKE_CURRENT_BINARY_DIR}/json_units
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
gyrochain_cli_test(tolerance.old_figure_name 2
  "--spec: unknown figure \"sensitivity_v_per_dps\": the sensitivity figure is sensitivity_mv_per_dps, in mV/(deg/s)" FIXED
  ARGS tolerance designs/adxrs150.json --trials 100 --spec sensitivity_v_per_dps=0.012:0.013)
gyrochain_cli_test(tolerance.spec_mv 0 "^spec +sensitivity_mv_per_dps in \\[11\\.875, 13\\.125\\]: 50\\.[0-9]* % pass$"
  ARGS tolerance designs/adxrs150.json --trials 20000 --spec sensitivity_mv_per_dps=11.875:13.125)
