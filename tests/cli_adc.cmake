# CLI tests of the chain's range and the ADC budget (docs/theory.md section 8): info, simulate,
# rnull and range name their node. Included by tests/CMakeLists.txt.
set(dbuf tests/data/adxrs150_buf_adc.json)  # the buffer drives the 0-3.3 V ADC directly
set(dadc designs/adxrs150_adc.json)

gyrochain_cli_test(adc.info_range_buf 0 "swing       -180 to \\+64 deg/s \\(output swing or ADC span\\)$" ARGS info ${dbuf})
gyrochain_cli_test(adc.info_limit_max 0 "  max       ADC input span (simulation.adc.max_v = 3.3 V at node buf)" FIXED
  ARGS info ${dbuf})
gyrochain_cli_test(adc.info_limit_min 0 "  min       RATEOUT swing (part.output_min_v = 0.25 V at node rateout)" FIXED
  ARGS info ${dbuf})
gyrochain_cli_test(adc.info_json_range 0 "\"range_max_dps\": 64\\.0026" ARGS info ${dbuf} --json)
gyrochain_cli_test(adc.info_json_limit 0 "\"key\": \"simulation\\.adc\\.max_v\"" ARGS info ${dbuf} --json)
gyrochain_cli_test(adc.info_json_budget 0 "\"attenuation_nyquist_db\": 31\\.71" ARGS info ${dadc} --json)
gyrochain_cli_test(adc.info_json_lsb 0 "\"lsb_v\": 0\\.0008056640625" ARGS info ${dadc} --json)
gyrochain_cli_test(adc.info_json_no_adc 0 "\"adc\": null" ARGS info designs/adxrs150.json --json)
gyrochain_cli_test(adc.info_text_budget 0 "  fs/2      500 Hz, 31.72 dB below DC" FIXED ARGS info ${dadc})
gyrochain_cli_test(adc.info_text_enob 0 "effective resolution 8\\.28 bits" ARGS info ${dadc})
# The range is honest: just inside it no conversion clips, just outside every one does and the run warns.
gyrochain_cli_test(adc.simulate_inside 0 "clipped samples: 0" FIXED
  ARGS simulate ${dbuf} --constant 63.9 --duration 0.1 --no-noise)
gyrochain_cli_test(adc.simulate_clips 0
  "warning: the ADC clipped 101 of 101 conversions: node buf left its input span [0, 3.3] V" FIXED
  ARGS simulate ${dbuf} --constant 64.1 --duration 0.1 --no-noise)
gyrochain_cli_test(adc.simulate_json 0 "\"adc_clipped_conversions\": 101" ARGS simulate ${dbuf} --constant 250 --duration 0.1 --json)
gyrochain_cli_test(adc.rnull_node 0 "\"output_node\": \"rateout\"" ARGS rnull ${dadc} --range=-50:250 --json)
gyrochain_cli_test(adc.rnull_node_text 0 "node             rateout" FIXED ARGS rnull ${dadc} --range=-50:250)
gyrochain_cli_test(adc.range_node 0 "\"output_node\": \"adc\"" ARGS range ${dadc} --rext 500k --json)
