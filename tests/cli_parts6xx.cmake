# CLI tests of the ADXRS6xx parts and the rated range (issue 15). Included by tests/CMakeLists.txt.

# ADXRS401: rated +/-75 deg/s [DS401 p.1; docs/sources/adxrs-datasheets.md] beside its +/-150 deg/s swing.
gyrochain_cli_test(info.rated_401 0 "^rated +\\+/-75 deg/s$" ARGS info designs/adxrs401.json)
gyrochain_cli_test(info.swing_401 0 "^swing +\\+/-150 deg/s \\(output swing or ADC span\\)$" ARGS info designs/adxrs401.json)
gyrochain_cli_test(info.usable_401 0 "^usable +\\+/-75 deg/s" ARGS info designs/adxrs401.json)
gyrochain_cli_test(info_json.rated_401 0 "\"rated_dps\": 75\\.0" ARGS info designs/adxrs401.json --json)
# ADXRS620 COUT 10 nF: f_out 88.42 Hz, internal pole 2500 Hz [DS620 p.3, p.9].
gyrochain_cli_test(info.fout_620 0 "^f_out +88\\.42 Hz" ARGS info designs/adxrs620.json)
gyrochain_cli_test(info.fmid_620 0 "^f_mid +2500 Hz \\(internal pole\\)" ARGS info designs/adxrs620.json)
gyrochain_cli_test(cout.fmid_620 0 "^f_mid +2500 Hz \\(internal pole\\)" ARGS cout designs/adxrs620.json --bandwidth 40)
gyrochain_cli_test(info.nocmid_620 0 "no CMID pin: internal pole at the bandwidth limit, 2500 Hz" ARGS info designs/adxrs620.json)
gyrochain_cli_test(info.selftest_620 0 "^  ST1 +-650 / -450 / -250 mV$" ARGS info designs/adxrs620.json)
# ADXRS652 REXT 1.07 MOhm: 5.99 mV/(deg/s) [DS652 p.9].
gyrochain_cli_test(info.sens_652 0 "^sensitivity 5\\.992 mV/\\(deg/s\\)" ARGS info designs/adxrs652_range.json)
# ADXRS642 REXT 225 kOhm: rated +/-450 deg/s from +/-250 [DS642 p.10].
gyrochain_cli_test(info.rated_642 0 "^rated +\\+/-450 deg/s \\(typ \\+/-450\\), x1\\.8 by REXT" ARGS info designs/adxrs642_range.json)
# ADXRS613: 12.5 mV/(deg/s), rated +/-150 [DS613 p.3].
gyrochain_cli_test(info.rated_613 0 "^rated +\\+/-150 deg/s$" ARGS info designs/adxrs613.json)
# VRATIO 3.3 V: 6 x 0.66 = 3.96 mV/(deg/s), null 1.65 V [DS620 p.10].
gyrochain_cli_test(info.vratio_620 0 "^sensitivity 3\\.96 mV/\\(deg/s\\)" ARGS info designs/adxrs620_3v3.json)
gyrochain_cli_test(info.vratio_null_620 0 "^null +1\\.65 V" ARGS info designs/adxrs620_3v3.json)
# The rated range is a requirement (issue 26): a full scale or a range past it gets the REXT that
# extends the rating; forced, rnull sizes RNULL alone, warns naming both, and does not fit.
gyrochain_cli_test(range.past_rated_401 0 "^usable +\\+/-2[0-9][0-9.]* deg/s"
  ARGS range designs/adxrs401.json --full-scale 200)
gyrochain_cli_test(rnull.past_rated_401 0 "warning: the range -100 to \\+100 deg/s reaches past the part's rated range of \\+/-75 deg/s"
  ARGS rnull designs/adxrs401.json --range -100:100 --force)
gyrochain_cli_test(rnull.past_rated_401_rext 0 "^fits +yes" ARGS rnull designs/adxrs401.json --range -100:100)
gyrochain_cli_test(rnull.rated_401 0 "^rated +\\+/-75 deg/s" ARGS rnull designs/adxrs401.json --range -60:60)
# Self-test after REXT: ADXRS620 with REXT 180 kOhm halves the table's shifts [DS620 p.3] (Eq. 1.14).
gyrochain_cli_test(range.selftest_620 0 "^  ST1 +-325 / -225 / -125 mV$" ARGS range designs/adxrs620.json --rext 180k)
gyrochain_cli_test(range_json.selftest_620 0 "\"rated_range\": \\{" ARGS range designs/adxrs620.json --rext 180k --json)
