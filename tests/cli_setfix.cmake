# CLI tests of issue 13's items 5 and 8: `--set NAME=VALUE` on every command that takes a design,
# `--write-design` on cout, rnull and range, and the defects (range --calibration, the phase from
# 0 Hz, unit slips, output nodes, units, rounding). Included by tests/CMakeLists.txt.

set(d150 designs/adxrs150.json)
set(dadc designs/adxrs150_adc.json)

# --set: the change reaches the figures; 27 nF instead of 22 nF lowers f_out to 32.75 Hz.
gyrochain_cli_test(set.info_cout 0 "\"f_out_hz\": 32\\.74" ARGS info ${d150} --set cout=27n --json)
gyrochain_cli_test(set.info_rext 0 "\"sensitivity_mv_per_dps\": 7\\.4664" ARGS info ${d150} --set rext=267k --json)
gyrochain_cli_test(set.info_rnull 0 "\"rnull_ohm\": 1200000" ARGS info ${d150} --set rnull=1.2M --set rnull.to=supply --json)
gyrochain_cli_test(set.stage 0 "RAA rateout aa 12000" ARGS spice ${dadc} --set RAA=12k)
gyrochain_cli_test(set.adc_bits 0 "\"bits\": 16" ARGS info ${dadc} --set adc.bits=16 --json)
gyrochain_cli_test(set.part 0 "\"supply_v\": 5\\.5" ARGS info ${d150} --set part.supply_v=5.5 --json)
# Every command that takes a design has the option.
foreach(cmd info response spice cout rnull range tolerance simulate step report)
  gyrochain_cli_test(set.help_${cmd} 0 "--set" ARGS ${cmd} --help)
endforeach()
gyrochain_cli_test(set.unknown_simulate 2 "^gyrochain: error: --set foo=1: unknown name" ARGS simulate ${d150} --constant 0 --set foo=1)
gyrochain_cli_test(set.unknown_report 2 "^gyrochain: error: --set foo=1: unknown name" NO_FILE build/set_never ARGS report ${d150} --out build/set_never --set foo=1)
foreach(cmd info response spice tolerance step)
  gyrochain_cli_test(set.unknown_${cmd} 2 "^gyrochain: error: --set foo=1: unknown name \"foo\" \\(allowed: cmid, cout, rext, rnull"
    ARGS ${cmd} ${d150} --set foo=1)
endforeach()
gyrochain_cli_test(set.bad_value 2 "^gyrochain: error: --set cout=-22n: /external/cout/value: must be >= 1e-15 F" ARGS info ${d150} --set cout=-22n)
gyrochain_cli_test(set.bad_suffix 2 "^gyrochain: error: --set cout=22q: /external/cout/value: " ARGS info ${d150} --set cout=22q)
gyrochain_cli_test(set.no_rail 2 "^gyrochain: error: --set rnull=1M: /external/rnull/to: missing" ARGS info ${d150} --set rnull=1M)
gyrochain_cli_test(set.no_equals 2 "^gyrochain: error: --set cout: expected NAME=VALUE" ARGS info ${d150} --set cout)
gyrochain_cli_test(set.stage_list 2 "the stage elements RAA, CAA, UBUF, RDIV1, RDIV2" ARGS info ${dadc} --set RBB=1k)
gyrochain_cli_test(set.needs_design 2 "--set requires --design" ARGS allan tests/data/nbs14.csv --column y --fs 1 --set cout=1n)

# Outputs name their node.
gyrochain_cli_test(node.cout_json 0 "\"output_node\": \"adc\"" ARGS cout ${dadc} --bandwidth 30 --json)
gyrochain_cli_test(node.step_json 0 "\"output_node\": \"adc\"" ARGS step ${dadc} --json)
gyrochain_cli_test(node.rnull_json 0 "\"output_node\": \"rateout\"" ARGS rnull ${dadc} --null-target 2.4 --json)

# --write-design: the written file loads, and `info` on it gives the calculator's figures
# (tests/write_design_check.sh runs the calculator, then info on its file, and compares).
foreach(case "cout;--bandwidth;30" "rnull;--range=-50:250" "range;--rext;330k")
  list(GET case 0 cmd)
  add_test(NAME cli.write_design.${cmd}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/write_design_check.sh $<TARGET_FILE:gyrochain> ${case}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
gyrochain_cli_test(write_design.bad_dir 2 "nodir/x\\.json: directory nodir does not exist" NO_FILE nodir/x.json
  ARGS cout ${d150} --bandwidth 30 --write-design nodir/x.json)
gyrochain_cli_test(write_design.bad_input 2 "--bandwidth: " NO_FILE build/wd_never.json
  ARGS cout ${d150} --bandwidth 500 --write-design build/wd_never.json)

# range --calibration with a measured null of 2.450 V: one story (issue 13).
gyrochain_cli_test(range.cal_null 0 "null +2\\.46765 V \\(the calibrated board" ARGS range ${d150} --rext 330k --calibration tests/data/calibration_null_2450.json)
gyrochain_cli_test(range.cal_retrim 0 "RNULL re-trim +16\\.5 Mohm to supply" ARGS range ${d150} --rext 330k --calibration tests/data/calibration_null_2450.json)
gyrochain_cli_test(range.cal_range 0 "\"range_min_dps\": -274\\.18" ARGS range ${d150} --rext 330k --calibration tests/data/calibration_null_2450.json --json)
gyrochain_cli_test(set.unknown_cout 2 "^gyrochain: error: --set foo=1: unknown name" ARGS cout ${d150} --bandwidth 30 --set foo=1)
# Text output rounded (issue 13 item 8): no number with more than 10 significant digits in the
# readable output of any command on any shipped design.
add_test(NAME text.rounded
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_text_rounding.py $<TARGET_FILE:gyrochain>
          ${CMAKE_CURRENT_BINARY_DIR}/text_rounded
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The phase continuous from 0 Hz at every point of a coarse sweep: 2 points from 0.1 Hz to 1 kHz
# on the ADC design give -229.57 deg at 1 kHz, as a sweep from 1 kHz does (was +130.43).
gyrochain_cli_test(phase.coarse_sweep 0 "^ +1000 +0\\.0357892 +-88\\.9250 +-229\\.5707 "
  ARGS response ${dadc} --from 0.1 --to 1k --points 2)
gyrochain_cli_test(phase.from_1k 0 "^ +1000 +0\\.0357892 +-88\\.9250 +-229\\.5707 "
  ARGS response ${dadc} --from 1k --to 10k --points 2)
# allan --design D --set: the one design with its changes gives both the conversion and the poles
# that limit the fit (Eq. 6.12); the poles used to come from the unchanged file. COUT 2.2 uF
# (0.4 Hz) against the file with that value, on the 100 Hz log of tests/cli_allan_logs.cmake.
add_test(NAME cli.set.allan_poles
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_allan_set.py $<TARGET_FILE:gyrochain>
          ${CMAKE_CURRENT_BINARY_DIR}/allan_log_100hz.csv ${CMAKE_CURRENT_BINARY_DIR}/allan_set
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.set.allan_poles PROPERTIES FIXTURES_REQUIRED allan_log_100hz)
