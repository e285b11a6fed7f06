# CLI tests of the chain room (issue 25): a part of another topology written as data only,
# tests/data/parts/test_lead.json (the ADXRS150 with an internal RZ-CZ network across ROUT),
# through every command that takes a design. Included by tests/CMakeLists.txt.
set(dlead tests/data/design_test_lead.json)
# The network's pole-zero pair narrows the ADXRS150's 39.69 Hz (tests/chain_test.cpp: the same
# figures as the network written as stages).
gyrochain_cli_test(chain.info 0 "^bandwidth +27\\.32 Hz" ARGS info ${dlead})
gyrochain_cli_test(chain.info_json 0 "\"model\": \"TEST-LEAD\"" ARGS info ${dlead} --json)
gyrochain_cli_test(chain.response 0 "^ +100 +" ARGS response ${dlead} --from 1 --to 100 --points 3)
# The part's own elements are tolerance slots, after its other internal elements, and the
# netlist path runs.
gyrochain_cli_test(chain.tolerance 0 "ROUT \\+/-1 %, RZ \\+/-1 %, CZ \\+/-5 %, CMID" ARGS tolerance ${dlead} --trials 200)
gyrochain_cli_test(chain.tolerance_path 0 "netlist path" ARGS tolerance ${dlead} --trials 200)
gyrochain_cli_test(chain.spice 0 "^CZ zint rateout 1e-8$" ARGS spice ${dlead})
gyrochain_cli_test(chain.design 0 "^-3 dB bandwidth >= 40 Hz at node adc +[0-9.]+ +\\+[0-9.]+ +pass$" ARGS design tests/data/requirements_test_lead.json)
# No analysis rebuilds a netlist or state space from a Design: outside make_chain (and the files
# tests/check_chain_rule.py names with their reasons) no source calls build_netlist(,
# chain_state_space( or state_space(.
add_test(NAME chain.no_rebuild COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_chain_rule.py
  ${PROJECT_SOURCE_DIR})
# cmid_pin is read only by the part reader, and has_pin("CMID") asked only there and in the chain
# builder: every other file asks Part::external_mid_capacitor() (or the Chain's), and the page asks
# the module's partPins (tests/check_cmid_rule.py).
add_test(NAME chain.cmid_pin_reader COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_cmid_rule.py
  ${PROJECT_SOURCE_DIR})
# A part whose core is data (issue 25 item 1): tests/data/parts/test_buffer.json declares its own
# "core", the ADXRS150's with an internal output buffer after ROUT (XAMP drives node amp, a
# follower XBUF and ROB 1 kOhm reach RATEOUT). COUT in series with ROB adds a zero at 7.2 kHz, so
# the ADXRS150's 39.69 Hz becomes 39.47 Hz (tests/chain_test.cpp); ngspice agrees on its deck
# (tests/spice_test.cpp, [chain][ngspice]).
set(dbuf tests/data/design_test_buffer.json)
gyrochain_cli_test(chain.core_info 0 "^bandwidth +39\\.47 Hz" ARGS info ${dbuf})
gyrochain_cli_test(chain.core_response 0 "^ +100 +4\\.46423 " ARGS response ${dbuf} --from 1 --to 100 --points 3)
gyrochain_cli_test(chain.core_tolerance 0 "ROUT \\+/-1 %, ROB \\+/-20 %, CMID \\+/-10 %, COUT" ARGS tolerance ${dbuf} --trials 200)
gyrochain_cli_test(chain.core_spice 0 "^EXBUF xbuf 0 amp xbuf 1000000000000$" ARGS spice ${dbuf})
gyrochain_cli_test(chain.core_design 0 "^-3 dB bandwidth >= 40 Hz at node adc +[0-9.]+ +\\+[0-9.]+ +pass$" ARGS design tests/data/requirements_test_buffer.json)
# --set on a row of a declared core with its own value writes into the part's "core" (it was
# offered as a name, then refused as "/part/internal/rob: unknown key").
gyrochain_cli_test(chain.core_set_row 0 "^ROB xbuf rateout 2000$" ARGS spice ${dbuf} --set part.rob=2k)
# A part's internal node is its own (item 3 of the task of issue 25): a stage on node "amp", which
# the test buffer's core row XAMP drives inside the part, is refused at make_chain with the stage,
# the row and where the row was read (exit 2, nothing written).
gyrochain_cli_test(bad.chain_internal_node 2
  "design_test_buffer_clash\\.json: /stages/0/nodes: stage RLOAD is on node \"amp\", inside the part TEST-BUFFER: its core row XAMP \\([^)]*test_buffer\\.json: /core/elements/6\\) uses it; rename the node in the stage or in the part"
  ARGS info tests/data/design_test_buffer_clash.json)
gyrochain_cli_test(bad.chain_internal_node_spice 2 "stage RLOAD is on node \"amp\"" NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/clash.cir
  ARGS spice tests/data/design_test_buffer_clash.json --out ${CMAKE_CURRENT_BINARY_DIR}/clash.cir)

# Each side of the usable range says what sets it, in info --json (the page shows these words):
# on the asymmetric design RATEOUT's swing sets the low side and the rated range the high one, so
# sides swapped in the JSON fail here (the page's test compares the page with that same JSON).
add_test(NAME cli.info.usable_set_by_sides
  COMMAND sh -c "$<TARGET_FILE:gyrochain> info designs/adxrs150_asymmetric.json --json | /usr/bin/python3 -c 'import json,sys; u=json.load(sys.stdin)[\"usable_set_by\"]; assert u == {\"min\": \"RATEOUT swing\", \"max\": \"the ADXRS150\\x27s rated range +/-150 deg/s\"}, u'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
