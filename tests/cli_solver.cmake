# CLI tests of the netlist solver's reductions: a capacitor across the part's ideal output is no
# state (docs/theory.md Eq. 3.4a), so every analysis accepts it (issue 29 item 3; it gave "op-amp
# XAMP has no feedback path", exit 3). Included by tests/CMakeLists.txt.
set(rcap tests/data/adxrs150_rateout_cap.json)
gyrochain_cli_test(solver.rateout_cap_info 0 "^sensitivity +12\\.5 mV/\\(deg/s\\)" ARGS info ${rcap})
gyrochain_cli_test(solver.rateout_cap_response 0 "^0\\.1,12\\.4999" ARGS response ${rcap} --csv)
gyrochain_cli_test(solver.rateout_cap_step 0 "^rise_time_s \\(10-90%\\)" ARGS step ${rcap})
gyrochain_cli_test(solver.rateout_cap_simulate 0 "^0,0,0,2\\.5$"
  ARGS simulate ${rcap} --step 100 --duration 0.01 --no-noise --out -)

# A circuit that cannot work as written is bad input (issue 24): every command that solves it
# exits 2 with the one-line message naming the stage, not 3 (kept for a numerical failure on a
# valid input).
set(pfb tests/data/bad/design_stage_positive_feedback.json)
foreach(cmd info step tolerance response)
  gyrochain_cli_test(solver.exit2_positive_feedback_${cmd} 2
    "tests/data/bad/design_stage_positive_feedback.json: /stages/1: op-amp U1 has positive feedback at DC" FIXED
    ARGS ${cmd} ${pfb})
endforeach()
gyrochain_cli_test(solver.exit2_no_dc_path_simulate 2
  "tests/data/bad/design_stage_series_caps.json: node n1 has no DC path" FIXED
  ARGS simulate tests/data/bad/design_stage_series_caps.json --constant 0 --duration 0.01 --no-noise --out -)
