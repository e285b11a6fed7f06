# CLI tests of the error budget's figures "not given" (issue 26 item 10): the ADXRS150's part file
# gives no null or sensitivity tempco, so its drift rows have no value (not 0 deg/s), name the
# figure to add, and the totals say they leave them out; in design, info, --json and the report.
# Included by tests/CMakeLists.txt.

set(budget_req designs/requirements/adxrs150_300dps_12bit.json)
gyrochain_cli_test(budget.design_not_given 0
  "^  ADXRS150 null drift \\(null\\) +not given  add null_tempco_v_per_k in the part file$" ARGS design ${budget_req})
gyrochain_cli_test(budget.design_totals_exclude 0
  "^  \\(the totals exclude the figures not given: .*ADXRS150 null drift, ADXRS150 sensitivity drift\\)$"
  ARGS design ${budget_req})
gyrochain_cli_test(budget.info_not_given 0 "^  ADXRS150 sensitivity drift \\(scale factor\\) +not given  add sensitivity_tempco_percent_per_k in the part file$"
  ARGS info designs/adxrs150_adc.json)
gyrochain_cli_test(budget.json_not_given 0 "\"not_given\": \"null_tempco_v_per_k in the part file\"" ARGS info designs/adxrs150_adc.json --json)
# No drift row of 0 deg/s (before: "ADXRS150 null drift (null)  0 deg/s  0 LSB"), and --json's
# value is null, with the totals' "excluded" naming the rows.
foreach(cmd design info)
  set(file ${budget_req})
  if(cmd STREQUAL info)
    set(file designs/adxrs150_adc.json)
  endif()
  add_test(NAME budget.${cmd}_no_zero_drift COMMAND $<TARGET_FILE:gyrochain> ${cmd} ${file} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(budget.${cmd}_no_zero_drift PROPERTIES FAIL_REGULAR_EXPRESSION "drift \\([a-z ]+\\) +0 deg/s")
endforeach()
add_test(NAME budget.json_null
  COMMAND sh -c "$<TARGET_FILE:gyrochain> info designs/adxrs150_adc.json --json | /usr/bin/python3 -c 'import json,sys; b=json.load(sys.stdin)[\"error_budget\"]; r={c[\"name\"]: c for c in b[\"contributors\"]}; d=r[\"ADXRS150 null drift\"]; assert d[\"dps\"] is None and d[\"lsb\"] is None, d; assert \"ADXRS150 null drift\" in b[\"excluded\"], b[\"excluded\"]; assert all(c[\"dps\"] is not None for c in b[\"contributors\"] if c[\"name\"] not in b[\"excluded\"])'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The report's budget table: a "not given" row and the sentence naming what the totals leave out.
add_test(NAME budget.report_not_given
  COMMAND sh -c "grep -q '<td colspan=\"2\">not given</td><td class=\"l\">add null_tempco_v_per_k in the part file</td>' ${CMAKE_CURRENT_BINARY_DIR}/report_shipped_adxrs150_adc/report.html && grep -q 'the totals exclude the figures not given: .*ADXRS150 null drift' ${CMAKE_CURRENT_BINARY_DIR}/report_shipped_adxrs150_adc/report.html")
set_tests_properties(budget.report_not_given PROPERTIES FIXTURES_REQUIRED report_shipped_adxrs150_adc)
# info's scale-factor errors are taken at the larger side of the usable range (theory Eq. 10.4),
# not at the swing's reach past the part's rating: the ADXRS150 of designs/adxrs150_adc.json swings
# to +/-180 deg/s but is rated +/-150, so S0's +/-10 % is 15 deg/s, not 18.
gyrochain_cli_test(budget.info_usable_full_scale 0 "^error budget at node adc \\(scale factor at 150 deg/s, the usable range's larger side; drifts over -40 to 85 C"
  ARGS info designs/adxrs150_adc.json)
gyrochain_cli_test(budget.info_usable_s0 0 "^  S0 tolerance \\(scale factor\\) +15 deg/s +[0-9.]+ LSB  \\+/-10 %: sensitivity moves 10 %, at 150 deg/s$"
  ARGS info designs/adxrs150_adc.json)
gyrochain_cli_test(budget.info_usable_json 0 "\"full_scale_dps\": 150\\.0"
  ARGS info designs/adxrs150_adc.json --json)
# One board, one budget: design takes the scale factor at the usable range's larger side too, as
# info does on the file design writes (before: design at the requested 400 deg/s of the ADXRS300
# asymmetric requirements, RSS 68.19 deg/s; info on its file at the usable 422.172 deg/s, 69.04).
gyrochain_cli_test(budget.design_usable_full_scale 0
  "^error budget at node adc \\(scale factor at 422.172 deg/s, the usable range's larger side; drifts over"
  ARGS design designs/requirements/adxrs300_asymmetric.json)
add_test(NAME budget.design_equals_info
  COMMAND sh -c "set -e; d=${CMAKE_CURRENT_BINARY_DIR}/budget_design_info; mkdir -p $d; $<TARGET_FILE:gyrochain> design designs/requirements/adxrs300_asymmetric.json --out $d/design.json | sed -n '/error budget at/,/^ *worst case/p' | sed 's/^ *//' > $d/design.txt; $<TARGET_FILE:gyrochain> info $d/design.json | sed -n '/error budget at/,/^ *worst case/p' | sed 's/^ *//' > $d/info.txt; grep -q '^RSS ' $d/info.txt; diff $d/design.txt $d/info.txt"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
