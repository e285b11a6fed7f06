# CLI tests of `gyrochain simulate` and `gyrochain step`: summaries, outputs, and every bad profile
# in tests/data/bad/{profile,simulate}_*. Included by tests/CMakeLists.txt.

set(sim_out ${CMAKE_CURRENT_BINARY_DIR}/sim_trace.csv)
set(sim_rd ${CMAKE_CURRENT_BINARY_DIR}/sim_readings.csv)
set(paper designs/profiles/paper_table1.json)

# The paper's schedule: 5 groups of 10 readings; the JSON keys the issue names.
foreach(key "\"samples\": 1550001" "\"duration_s\": 1550\\.0" "\"method\": \"exact\"" "\"seed\": 1,"
            "\"clipped_samples\": 0" "\"rate_dps\": 135\\.0" "\"count\": 10" "\"mean_output_v\": 4\\.18")
  string(MAKE_C_IDENTIFIER "${key}" id)
  gyrochain_cli_test(simulate.paper_json_${id} 0 "${key}" ARGS simulate designs/adxrs150.json --profile ${paper} --json)
endforeach()
gyrochain_cli_test(simulate.paper_table 0 "^ +5 +60 +10 +3\\.2" ARGS simulate designs/adxrs150.json --profile ${paper})
gyrochain_cli_test(simulate.ieee 0 "\"rate_dps\": -150\\.0" ARGS simulate designs/adxrs150.json
  --profile designs/profiles/ieee_scale_factor.json --json)
# Quick profiles, the trace on stdout, odeint.
gyrochain_cli_test(simulate.stdout_header 0 "^time_s,rate_true_dps,rate_ref_dps,output_v$"
  ARGS simulate designs/adxrs150.json --step 100 --duration 0.01 --out -)
gyrochain_cli_test(simulate.stdout_null 0 "^0,0,0,2\\.5$" ARGS simulate designs/adxrs150.json --step 100 --duration 0.01 --no-noise --out -)
gyrochain_cli_test(simulate.constant 0 "\"samples\": 1001" ARGS simulate designs/adxrs150.json --constant 10 --duration 1 --json)
gyrochain_cli_test(simulate.ramp 0 "\"samples\": 101" ARGS simulate designs/adxrs150.json --ramp 10 --duration 0.1 --fs 1k --json)
gyrochain_cli_test(simulate.sine 0 "\"samples\": 10001" ARGS simulate designs/adxrs150.json --sine 10:20 --duration 1 --fs 10k --json)
gyrochain_cli_test(simulate.odeint 0 "\"stepper\": \"runge_kutta_dopri5\"" ARGS simulate designs/adxrs150.json --step 10 --duration 0.1 --method odeint --json)
# designs/adxrs150_adc.json has a 12-bit 0-3.3 V ADC at 1 kHz: the trace gets adc_code, and the
# noise-free null (2.5 V through the 2/3 divider: 1.6667 V) is code round(1.6667/3.3 * 4096) = 2069.
gyrochain_cli_test(simulate.adc_design_header 0 "^time_s,rate_true_dps,rate_ref_dps,output_v,adc_code$"
  ARGS simulate designs/adxrs150_adc.json --step 10 --duration 0.01 --out -)
gyrochain_cli_test(simulate.adc_design_null_code 0 "^0,0,0,1\\.66[0-9]+,2069$"
  ARGS simulate designs/adxrs150_adc.json --step 10 --duration 0.01 --no-noise --out -)
gyrochain_cli_test(simulate.rosenbrock 0 "\"stepper\": \"rosenbrock4\"" ARGS simulate designs/adxrs150_adc.json --step 10 --duration 0.02 --method odeint --json)
gyrochain_cli_test(simulate.clipped 0 "\"clipped_samples\": [1-9]" ARGS simulate designs/adxrs150.json --constant 250 --duration 1 --json)
gyrochain_cli_test(simulate.off 0 "\"samples\": 11" ARGS simulate designs/adxrs150.json --constant 0 --duration 0.01 --off white_noise,clipping --json)
gyrochain_cli_test(simulate.readings_file 0 "\"readings\": 50" ARGS simulate designs/adxrs150.json --profile ${paper} --readings ${sim_rd} --json)

# step: the keys under simulated and analytic.
foreach(key "\"rise_time_s\": 0\\.0087" "\"settling_time_s\": 0\\.015" "\"overshoot_percent\": 0\\.0" "\"delay_s\": 0\\.0032"
            "\"simulated\": \\{" "\"analytic\": \\{" "\"method\": \"closed_form\"")
  string(MAKE_C_IDENTIFIER "${key}" id)
  gyrochain_cli_test(step.json_${id} 0 "${key}" ARGS step designs/adxrs150.json --json)
endforeach()
gyrochain_cli_test(step.table 0 "^rise_time_s \\(10-90%\\)" ARGS step designs/adxrs150.json)
gyrochain_cli_test(step.stages 0 "\"method\": \"state_space\"" ARGS step designs/adxrs150_adc.json --json)
# A sample longer than a tenth of the rise time (theory Eq. 4.15): at 1 Hz the simulated rise is
# 0.80 s against the analytic 8.8 ms, which the output says, naming the rate that resolves it
# (10/t_r); at the default 100 kHz no warning.
gyrochain_cli_test(step.coarse_fs_warns 0 "^warning: a sample \\(1 s at 1 Hz\\) is longer than a tenth of the analytic rise time \\(0\\.008795 s\\): .* a sample rate of 1137 Hz or more resolves it \\(Eq\\. 4\\.15\\)$"
  ARGS step designs/adxrs150.json --fs 1)
gyrochain_cli_test(step.coarse_fs_warns_json 0 "^ +\"a sample \\(0\\.01 s at 100 Hz\\) is longer than a tenth"
  ARGS step designs/adxrs150.json --fs 100 --json)
gyrochain_cli_test(step.fine_fs_no_warning 0 "\"warnings\": \\[\\]" ARGS step designs/adxrs150.json --json)

# Bad input: one line, exit 2, no output file.
gyrochain_cli_test(simulate.bad_profile_window 2 "profile_window_too_long\\.json: /plateaus/0/window_s: the averaging window"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_window_too_long.json --out ${sim_out})
gyrochain_cli_test(simulate.bad_profile_type 2 "profile_unknown_type\\.json: /type: unknown profile type \"warp\""
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_unknown_type.json --out ${sim_out})
gyrochain_cli_test(simulate.bad_profile_key 2 "profile_unknown_key\\.json: /rate: unknown key"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_unknown_key.json --out ${sim_out})
gyrochain_cli_test(simulate.bad_profile_empty 2 "profile_no_plateaus\\.json: /plateaus: must list at least one plateau"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_no_plateaus.json --out ${sim_out})
gyrochain_cli_test(simulate.bad_profile_freq 2 "profile_negative_frequency\\.json: /frequency_hz"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_negative_frequency.json --out ${sim_out})
gyrochain_cli_test(simulate.bad_profile_syntax 2 "profile_truncated\\.json: "
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_truncated.json --out ${sim_out})
# Found by fuzz_profile (2026-12-14): a number beyond double's range was an internal error.
gyrochain_cli_test(simulate.bad_profile_overflow 2 "profile_number_overflow\\.json: line 3, column 15: invalid JSON: number 1e999 is beyond the range of a double"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_number_overflow.json --out ${sim_out})
gyrochain_cli_test(simulate.bad_profile_fuzz_overflow 2 "profile_fuzz_number_overflow\\.json: line 1, column 1: invalid JSON: number 4444444444444444444444444e44444444444\\.\\.\\. is beyond"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile tests/data/bad/profile_fuzz_number_overflow.json --out ${sim_out})
# A bad --out must not leave the --readings file behind (both paths are checked first).
set(sim_rd_left ${CMAKE_CURRENT_BINARY_DIR}/sim_readings_left.csv)
gyrochain_cli_test(simulate.bad_out_keeps_no_readings 2 "no/such/dir/t.csv: directory no/such/dir does not exist" FIXED
  NO_FILE ${sim_rd_left} ARGS simulate designs/adxrs150.json --profile designs/profiles/paper_table1.json
  --readings ${sim_rd_left} --out no/such/dir/t.csv)
gyrochain_cli_test(simulate.bad_window 2 "the averaging window \\(0\\.0001 s\\) holds no sample"
  NO_FILE ${sim_rd} ARGS simulate designs/adxrs150.json --profile tests/data/bad/simulate_empty_window.json --readings ${sim_rd})
gyrochain_cli_test(simulate.bad_adc 2 "simulate_bad_adc\\.json: /simulation/adc/bits"
  NO_FILE ${sim_out} ARGS simulate tests/data/bad/simulate_bad_adc.json --constant 0 --out ${sim_out})
gyrochain_cli_test(simulate.missing_profile 2 "^gyrochain: error: no profile: give exactly one of"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --out ${sim_out})
gyrochain_cli_test(simulate.two_profiles 2 "more than one profile"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --constant 1 --step 2 --out ${sim_out})
gyrochain_cli_test(simulate.bad_method 2 "--method: must be exact or odeint"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --constant 1 --method euler --out ${sim_out})
gyrochain_cli_test(simulate.bad_fs 2 "--fs: "
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --constant 1 --fs -5 --out ${sim_out})
gyrochain_cli_test(simulate.bad_sine 2 "--sine: expected A:B"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --sine 10 --out ${sim_out})
gyrochain_cli_test(simulate.bad_duration 2 "--duration: duration must be in"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --constant 1 --duration 0 --out ${sim_out})
gyrochain_cli_test(simulate.too_many_samples 2 "more than 2e8 samples"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --constant 1 --duration 1e6 --fs 1k --out ${sim_out})
gyrochain_cli_test(simulate.readings_not_schedule 2 "--readings: only a schedule profile has readings"
  NO_FILE ${sim_rd} ARGS simulate designs/adxrs150.json --constant 1 --readings ${sim_rd})
gyrochain_cli_test(simulate.json_stdout 2 "--out -: the trace goes to stdout"
  ARGS simulate designs/adxrs150.json --constant 1 --out - --json)
gyrochain_cli_test(simulate.bad_off 2 "--off: unknown effect \"wind\""
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --constant 1 --off wind --out ${sim_out})
gyrochain_cli_test(simulate.duration_with_file 2 "--duration: a profile file sets its own duration"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile ${paper} --duration 5 --out ${sim_out})
gyrochain_cli_test(step.zero_rate 2 "--rate: the step must be non-zero" ARGS step designs/adxrs150.json --rate 0)
gyrochain_cli_test(step.bad_fs 2 "--fs: must be" ARGS step designs/adxrs150.json --fs 0)

# Every shipped design simulates and gives step metrics.
file(GLOB sim_designs RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/designs/*.json)
foreach(d ${sim_designs})
  get_filename_component(n ${d} NAME_WE)
  gyrochain_cli_test(simulate.design_${n} 0 "\"samples\": 101" ARGS simulate ${d} --step 10 --duration 0.1 --json)
  gyrochain_cli_test(step.design_${n} 0 "\"rise_time_s\": [0-9]" ARGS step ${d} --rate 10 --json)
endforeach()
gyrochain_cli_test(simulate.bad_seed 2 "--seed: must be an integer" ARGS simulate designs/adxrs150.json --constant 1 --seed -1)
gyrochain_cli_test(simulate.off_repeated 0 "\"samples\": 11" ARGS simulate designs/adxrs150.json --off white_noise --off clipping --constant 0 --duration 0.01 --json)

# The part's second-order tempcos (Eq. 4.7): their ranges are checked like every part key.
gyrochain_cli_test(bad.simulate_null_tempco2_range 2
  "--set part.null_tempco2_v_per_k2=0.5: /part/null_tempco2_v_per_k2: must be <= 0.1, got 0.5" FIXED
  ARGS simulate designs/adxrs613.json --constant 0 --set part.null_tempco2_v_per_k2=0.5)
gyrochain_cli_test(bad.simulate_sensitivity_tempco2_range 2
  "--set part.sensitivity_tempco2_percent_per_k2=-2: /part/sensitivity_tempco2_percent_per_k2: must be >= -1, got -2"
  FIXED ARGS simulate designs/adxrs613.json --constant 0 --set part.sensitivity_tempco2_percent_per_k2=-2)
# Self-test asserted by a profile (issue 15 item 5): the pins' equivalent rates ST/S0 (Eq. 1.14),
# the trace's self_test column, and the errors.
gyrochain_cli_test(simulate.self_test_620 0 "^self-test: ST1 -75 deg/s, ST2 \\+75 deg/s equivalent input \\(typ column, Eq\\. 1\\.14\\), asserted in 1000 samples$"
  ARGS simulate designs/adxrs620.json --profile designs/profiles/self_test.json --no-noise)
gyrochain_cli_test(simulate.self_test_620_min 0 "\"st1_dps\": -108\\.33"
  ARGS simulate designs/adxrs620.json --profile designs/profiles/self_test.json --no-noise --self-test-column min --json)
gyrochain_cli_test(simulate.self_test_header 0 "^time_s,rate_true_dps,rate_ref_dps,output_v,self_test$"
  ARGS simulate designs/adxrs620.json --profile designs/profiles/self_test.json --no-noise --out -)
gyrochain_cli_test(simulate.self_test_row 0 "^0\\.25,0,0,2\\.[0-9]+,1$"
  ARGS simulate designs/adxrs620.json --profile designs/profiles/self_test.json --no-noise --out -)
gyrochain_cli_test(simulate.self_test_no_figures 2 "self_test: /segments/1/self_test: the profile asserts st1 but the part ADXRS150 has no self_test figures"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs150.json --profile designs/profiles/self_test.json --out ${sim_out})
gyrochain_cli_test(simulate.self_test_blank_column 2 "self_test: /segments/1/self_test: the part ADXRS613 gives no max figure for st1"
  NO_FILE ${sim_out} ARGS simulate designs/adxrs613.json --profile designs/profiles/self_test.json --self-test-column max --out ${sim_out})
gyrochain_cli_test(simulate.self_test_bad_column 2 "--self-test-column: must be min, typ or max, got \"median\""
  NO_FILE ${sim_out} ARGS simulate designs/adxrs620.json --profile designs/profiles/self_test.json --self-test-column median --out ${sim_out})
gyrochain_cli_test(simulate.bad_profile_self_test 2 "profile_self_test_pin\\.json: /segments/1/self_test: must be \"st1\", \"st2\" or \"none\", got \"st3\""
  NO_FILE ${sim_out} ARGS simulate designs/adxrs620.json --profile tests/data/bad/profile_self_test_pin.json --out ${sim_out})
