# The docs' console sessions are run and their output matched (tests/doc_test.py).
add_test(NAME docs.commands
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_test.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:gyrochain>)
set_tests_properties(docs.commands PROPERTIES TIMEOUT 600)
