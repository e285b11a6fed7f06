# CLI tests of `gyrochain design REQ.json [--out DESIGN.json] [--json]` (issue 13 item 2): the
# example end to end, the JSON keys, the infeasible cases and bad inputs with no file left behind.
# The file written, loaded by `info`, ngspice and the yield are checked in tests/synthesis_test.cpp.
# Included by tests/CMakeLists.txt.

set(req_example designs/requirements/adxrs150_300dps_12bit.json)
set(design_out ${CMAKE_CURRENT_BINARY_DIR}/design_cli_out.json)

gyrochain_cli_test(design.example_table 0 "range_max_dps|requirement +achieved +margin +result" ARGS design ${req_example})
gyrochain_cli_test(design.example_pass 0 "attenuation >= 40 dB at fs/2 = 500 Hz at node adc +[0-9.]+ +[+][0-9.]+  pass" ARGS design ${req_example})
gyrochain_cli_test(design.example_yield 0 "yield +[0-9.]+ % \\(95 % interval [0-9.]+ to [0-9.]+ %. target 99 %\\), 10000 trials, seed 1"
  ARGS design ${req_example})
gyrochain_cli_test(design.example_bom 0 "REXT +resistor +[0-9.]+ kohm +1 % +E[0-9]+ " ARGS design ${req_example})
gyrochain_cli_test(design.example_choices 0 "anti-alias filter +(first|second)-order" ARGS design ${req_example})
foreach(key requirements_file output_node opamp design_file choices requirements yield low_percent high_percent
            trials seed bill_of_materials tolerance_percent value_text warnings)
  gyrochain_cli_test(design.key_${key} 0 "\"${key}\":" ARGS design ${req_example} --json)
endforeach()
gyrochain_cli_test(design.json_pass 0 "\"pass\": true" ARGS design ${req_example} --json)
gyrochain_cli_test(design.json_node 0 "\"output_node\": \"adc\"" ARGS design ${req_example} --json)

# Infeasible requirements exit 2 naming the requirement and what would work, and write nothing.
gyrochain_cli_test(design.infeasible_range 2 "range_max_dps: .*rate limit.*widest possible"
  NO_FILE ${design_out} ARGS design designs/requirements/adxrs150_infeasible.json --out ${design_out})
gyrochain_cli_test(design.infeasible_alias 2 "alias_rejection_db: .*bandwidth_min_hz.*a sample rate of"
  NO_FILE ${design_out} ARGS design tests/data/requirements_alias_infeasible.json --out ${design_out})

# Bad inputs: one line, exit 2, no --out file.
gyrochain_cli_test(design.missing_file 2 "no_such_requirements\\.json" NO_FILE ${design_out}
  ARGS design tests/data/no_such_requirements.json --out ${design_out})
gyrochain_cli_test(design.malformed 2 "requirements_truncated\\.json" NO_FILE ${design_out}
  ARGS design tests/data/bad/requirements_truncated.json --out ${design_out})
gyrochain_cli_test(design.bad_value 2 "requirements_range_reversed\\.json" NO_FILE ${design_out}
  ARGS design tests/data/bad/requirements_range_reversed.json --out ${design_out})
foreach(req adxrs150_no_rext adxrs300_asymmetric adxrs620_200dps_16bit adxrs150_50hz_12bit_lsb)
  gyrochain_cli_test(design.${req} 0 "\"pass\": true" ARGS design designs/requirements/${req}.json --json)
endforeach()
gyrochain_cli_test(design.out_dir_missing 2 "no_such_dir" ARGS design ${req_example} --out /no_such_dir/d.json)
gyrochain_cli_test(design.no_args 2 "requirements" ARGS design)
# A ratiometric part's supply (vratio_v, Eq. 1.13): the design written carries it, and info on it
# gives the part's figures at 3.3 V (6 x 0.66 = 3.96 mV/(deg/s) at RATEOUT [DS620 p.10]).
set(design_3v3 ${CMAKE_CURRENT_BINARY_DIR}/design_3v3.json)
add_test(NAME design.vratio_write
  COMMAND $<TARGET_FILE:gyrochain> design tests/data/requirements_adxrs620_3v3.json --out ${design_3v3}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(design.vratio_write PROPERTIES FIXTURES_SETUP design_3v3)
gyrochain_cli_test(design.vratio_info 0 "^VRATIO +3\\.3 V \\(ratiometric" ARGS info ${design_3v3})
set_tests_properties(cli.design.vratio_info PROPERTIES FIXTURES_REQUIRED design_3v3)
gyrochain_cli_test(design.vratio_fixed_part 2 "requirements_vratio_fixed_part\\.json: /vratio_v: the part ADXRS150 is not ratiometric"
  NO_FILE ${design_out} ARGS design tests/data/bad/requirements_vratio_fixed_part.json --out ${design_out})
