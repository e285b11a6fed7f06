# CLI tests of the foundation: info, response and spice on every shipped design, bad designs
# and bad options. Included by tests/CMakeLists.txt.

file(GLOB GYROCHAIN_SHIPPED_DESIGNS RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/designs/*.json)
foreach(design ${GYROCHAIN_SHIPPED_DESIGNS})
  get_filename_component(stem ${design} NAME_WE)
  gyrochain_cli_test(info.${stem} 0 "^sensitivity +[0-9.]+ mV/\\(deg/s\\)" ARGS info ${design})
  gyrochain_cli_test(info_json.${stem} 0 "\"bandwidth_hz\": [0-9.]+" ARGS info ${design} --json)
  gyrochain_cli_test(response.${stem} 0 "^frequency_hz,gain_mv_per_dps,magnitude_db,phase_deg,group_delay_s$"
    ARGS response ${design} --from 0.1 --to 10k --points 41 --csv)
  gyrochain_cli_test(response_json.${stem} 0 "\"points\": \\["
    ARGS response ${design} --from 1 --to 1k --points 4 --json)
  gyrochain_cli_test(spice.${stem} 0 "^\\.end$" ARGS spice ${design} --ac 0.1:10k:10)
endforeach()

# The paper's ADXRS150: the numbers scripts/demo prints (issue 2, "Done when").
foreach(line "sensitivity 12.5 mV/\\(deg/s\\)" "null +2.5 V" "f_mid +353.7 Hz" "f_out +40.19 Hz"
             "bandwidth +39.69 Hz" "swing +\\+/-180 deg/s \\(output swing or ADC span\\)$")
  string(REGEX REPLACE "[^a-z_]+" "_" tag "${line}")
  gyrochain_cli_test(info.adxrs150_summary.${tag} 0 "^${line}" ARGS info designs/adxrs150.json)
endforeach()

# An AC-coupled chain (issue 14): the bandwidth and noise are referenced to the passband peak, and
# info says so; the noise bandwidth is finite (it was 2.8e33 Hz, normalised by H(0) = 0).
gyrochain_cli_test(info.ac_coupled_reference 0
  "^bandwidth +[0-9.]+ Hz \\(chain -3 dB, referenced to the passband peak \\|H\\| = [0-9.]+ mV/\\(deg/s\\) at [0-9.]+ Hz\\)"
  ARGS info tests/data/adxrs150_ac_coupled.json)
gyrochain_cli_test(info.ac_coupled_noise 0 "^noise +[0-9.]+ deg/s rms \\([0-9.]+ deg/s/rtHz over [0-9.]+ Hz noise"
  ARGS info tests/data/adxrs150_ac_coupled.json)

# Bad designs: one test per file, the expected message from design_expected.tsv.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/data/bad/design_expected.tsv bad_rows)
foreach(row ${bad_rows})
  if(row MATCHES "^#")
    continue()
  endif()
  # The message may hold a `;`: split with a regex, not into a list.
  string(REGEX MATCH "^([^\t]*)\t([^\t]*)\t([^\t]*)\t(.*)$" _ "${row}")
  set(file "${CMAKE_MATCH_1}")
  set(code "${CMAKE_MATCH_2}")
  set(sub "${CMAKE_MATCH_3}")
  set(text "${CMAKE_MATCH_4}")
  get_filename_component(stem ${file} NAME_WE)
  gyrochain_cli_test(bad.${stem} ${code} "tests/data/bad/${file}: ${text}" FIXED
    ARGS ${sub} tests/data/bad/${file})
endforeach()

# Bad options and missing files.
set(d designs/adxrs150.json)
gyrochain_cli_test(bad.missing_design 2 "nope.json: no such file" FIXED ARGS info nope.json)
gyrochain_cli_test(bad.design_is_directory 2 "designs: is a directory" FIXED ARGS info designs)
gyrochain_cli_test(bad.no_subcommand 2 "a subcommand is required \\(one of: info, response, .*, export\\); gyrochain --help describes them" ARGS)
# Flags but no subcommand: the same line, not CLI11's own words.
gyrochain_cli_test(bad.no_subcommand_flag_only 2 "a subcommand is required \\(one of: info, .*\\); gyrochain --help" ARGS --json)
gyrochain_cli_test(bad.unknown_subcommand 2 "unknown subcommand \"frobnicate\"" FIXED ARGS frobnicate)
gyrochain_cli_test(bad.points_zero 2 "--points: must be >= 1, got 0" FIXED ARGS response ${d} --points 0)
gyrochain_cli_test(bad.points_negative 2 "--points: must be >= 1, got -5" FIXED ARGS response ${d} --points -5)
# An option typed as a whole number says so in gyrochain's words, not CLI11's "Could not convert:
# --points = many" (src/cli/main.cpp, conversion_text).
gyrochain_cli_test(bad.points_text 2 "^gyrochain: error: --points: must be an integer, got \"many\"$" ARGS response ${d} --points many)
gyrochain_cli_test(bad.points_exponent 2 "^gyrochain: error: --points: must be an integer, got \"1e3\"$" ARGS response ${d} --points 1e3)
gyrochain_cli_test(bad.threads_negative 2 "^gyrochain: error: --threads: must be an integer >= 0, got \"-1\"$" ARGS tolerance ${d} --trials 100 --threads -1)
gyrochain_cli_test(bad.per_decade_text 2 "^gyrochain: error: --per-decade: must be an integer, got \"x\"$" ARGS allan tests/data/allan_static_adxrs150.csv --column output_v --per-decade x)
gyrochain_cli_test(bad.report_trials_fraction 2 "^gyrochain: error: --trials: must be an integer, got \"2.5\"$" NO_FILE ${CMAKE_BINARY_DIR}/never_written_report
  ARGS report ${d} --out ${CMAKE_BINARY_DIR}/never_written_report --trials 2.5)
gyrochain_cli_test(bad.from_above_to 2 "--from: must not exceed --to" FIXED ARGS response ${d} --from 10k --to 1)
gyrochain_cli_test(bad.from_zero 2 "--from: must be > 0 Hz, got 0" FIXED ARGS response ${d} --from 0)
gyrochain_cli_test(bad.from_nan 2 "--from: not a number: \"nan\"" FIXED ARGS response ${d} --from nan)
gyrochain_cli_test(bad.to_wrong_unit 2 "--to: cannot read \"10kF\" as a value in Hz" FIXED ARGS response ${d} --to 10kF)
gyrochain_cli_test(bad.json_and_csv 2 "--json and --csv: choose one" FIXED ARGS response ${d} --json --csv)
gyrochain_cli_test(bad.spice_ac_form 2 "--ac: expected A:B:C, got \"1:10\"" FIXED ARGS spice ${d} --ac 1:10)
gyrochain_cli_test(bad.spice_ac_reversed 2 "--ac: need 0 < FROM <= TO" FIXED ARGS spice ${d} --ac 10k:1:10)
gyrochain_cli_test(bad.spice_tran 2 "--tran: need 0 < STEP < STOP" FIXED ARGS spice ${d} --tran 1:0.1)
set(pwl_args spice ${d} --tran 1m:1500 --profile ${CMAKE_SOURCE_DIR}/designs/profiles/paper_table1.json
  --max-step 0.1m --options "reltol=1e-8")
gyrochain_cli_test(spice.profile_pwl 0 "^VRATE rate 0 DC 0 AC 1 PWL\\(0 135 309\\.999 135 310 120 619\\.999 120$" ARGS ${pwl_args})
gyrochain_cli_test(spice.profile_max_step 0 "^\\.tran 0\\.001 1500 0 0\\.0001$" ARGS ${pwl_args})
gyrochain_cli_test(spice.profile_options 0 "^\\.options reltol=1e-8$" ARGS ${pwl_args})
gyrochain_cli_test(bad.spice_profile_no_tran 2 "--profile: needs --tran STEP:STOP" FIXED
  ARGS spice ${d} --profile ${CMAKE_SOURCE_DIR}/designs/profiles/paper_table1.json)
gyrochain_cli_test(bad.spice_profile_and_rate 2 "--rate: the rate comes from --profile, give one or the other" FIXED
  ARGS spice ${d} --tran 1m:1 --rate 50 --profile ${CMAKE_SOURCE_DIR}/designs/profiles/paper_table1.json)
gyrochain_cli_test(bad.spice_profile_missing 2 "no_such_profile.json" FIXED
  ARGS spice ${d} --tran 1m:1 --profile no_such_profile.json)
gyrochain_cli_test(bad.spice_max_step 2 "--max-step: must be > 0 s, got \"-1\"" FIXED ARGS spice ${d} --tran 1m:1 --max-step -1)
gyrochain_cli_test(bad.spice_max_step_no_tran 2 "--max-step: needs --tran" FIXED ARGS spice ${d} --max-step 1u)
gyrochain_cli_test(bad.spice_tran_samples 2 "--tran: 1000000 s at 1e-6 s is more than 1e7 samples" FIXED
  ARGS spice ${d} --tran 1u:1e6 --profile ${CMAKE_SOURCE_DIR}/designs/profiles/paper_table1.json)
# The CSV header goes out only after the limits are checked (stdout stays empty on the error).
gyrochain_cli_test(bad.response_csv_reversed 2 "--from: must not exceed --to" FIXED
  ARGS response ${d} --from 10 --to 1 --points 5 --csv)
gyrochain_cli_test(bad.spice_out_dir 2 "no/such/dir/deck.cir: directory no/such/dir does not exist" FIXED
  NO_FILE no/such/dir/deck.cir ARGS spice ${d} --out no/such/dir/deck.cir)
gyrochain_cli_test(bad.spice_bad_design_no_file 2 "design_negative_cout.json" FIXED
  NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/bad_deck.cir
  ARGS spice tests/data/bad/design_negative_cout.json --out ${CMAKE_CURRENT_BINARY_DIR}/bad_deck.cir)

# info's f_out is Eq. 1.6's COUT pole: with stages it is labelled the closed form from COUT alone,
# not the chain's output pole (the stages shape it; their poles and bandwidth follow).
gyrochain_cli_test(info.f_out_closed_form_with_stages 0
  "^f_out +[0-9.]+ Hz \\(closed form 1/\\(2 pi ROUT' COUT\\) from COUT alone; the stages shape the output"
  ARGS info designs/adxrs150_adc.json)
gyrochain_cli_test(info.f_out_output_pole_without_stages 0 "^f_out +40\\.19 Hz \\(output pole\\)$"
  ARGS info designs/adxrs150.json)
