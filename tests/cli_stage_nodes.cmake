# A stage on a node nothing else in the chain uses (a typo'd node name) is refused when the chain
# is built, naming the file, the stage's node field and the nodes it may use; it used to run, and
# `info` exited 3 with "no -3 dB point ... does not roll off". Included by tests/CMakeLists.txt.
gyrochain_cli_test(bad.stage_dangling_node 2 "design_dangling_stage\\.json: /stages/3/nodes/1: stage RDIV1 is on node \"nowhere\", which nothing else in the chain uses, so the stage reaches nothing there: put it on one of the chain's nodes \\(aa, adc, buf, gnd, mid, rateout, sumj, vref, vs\\)$"
  ARGS info tests/data/design_dangling_stage.json)
gyrochain_cli_test(bad.stage_dangling_node_response 2 "stage RDIV1 is on node \"nowhere\", which nothing else"
  ARGS response tests/data/design_dangling_stage.json)
