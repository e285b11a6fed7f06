# CLI tests of the paper reproduction (docs/paper-reproduction.md): the shipped readings
# designs/data/paper_like_readings.csv regenerate byte for byte from the documented command, and
# `calibrate` on them gives scatter of the paper's order. Included by tests/CMakeLists.txt.

set(repro_csv designs/data/paper_like_readings.csv)
set(repro_regen ${CMAKE_CURRENT_BINARY_DIR}/paper_like_readings_regen.csv)

# (a) The documented command, written to the build dir, then compared with the shipped file.
gyrochain_cli_test(repro.regenerate 0 "^design adxrs150_paper_bench, profile paper_table1 \\(schedule\\).* seed 1$"
  ARGS simulate designs/adxrs150_paper_bench.json --profile designs/profiles/paper_table1.json
       --seed 1 --readings ${repro_regen})
set_tests_properties(cli.repro.regenerate PROPERTIES FIXTURES_SETUP repro_regen)
add_test(NAME cli.repro.regenerated_identical
  COMMAND ${CMAKE_COMMAND} -E compare_files ${repro_regen} ${PROJECT_SOURCE_DIR}/${repro_csv})
set_tests_properties(cli.repro.regenerated_identical PROPERTIES FIXTURES_REQUIRED repro_regen)

# (b) Scatter of the paper's order (paper: R^2 = 0.9986, largest errors 2.26 / 2.13 / 2.21 %):
# R^2 in [0.995, 0.9995), and each of the three largest errors under 3 %.
gyrochain_cli_test(repro.r2_band 0 "R\\^2 = 0\\.99([5-8][0-9]*|9[0-4][0-9]*);"
  ARGS calibrate ${repro_csv} --design designs/adxrs150.json)
gyrochain_cli_test(repro.max_own_group 0 "^  own-group k +[0-2]\\.[0-9]+ %"
  ARGS calibrate ${repro_csv} --design designs/adxrs150.json)
gyrochain_cli_test(repro.max_mean_k 0 "^  mean k +[0-2]\\.[0-9]+ %"
  ARGS calibrate ${repro_csv} --design designs/adxrs150.json)
gyrochain_cli_test(repro.max_fitted_line 0 "^  fitted line +[0-2]\\.[0-9]+ %"
  ARGS calibrate ${repro_csv} --design designs/adxrs150.json)
# All 50 readings used, none clipped.
gyrochain_cli_test(repro.readings_used 0 "^readings +50 used, 0 rejected"
  ARGS calibrate ${repro_csv} --design designs/adxrs150.json)
