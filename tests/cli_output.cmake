# CLI tests of output safety (issue 24 items 1 and 2): tests/output_safety.sh, one case each.
foreach(case same_file report_input report_stamp report_paths report_unwritable atomic no_shell
        interrupt_compute interrupt_render design_stdout
        progress_tty progress_long_tty)
  add_test(NAME output.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_safety.sh ${case} $<TARGET_FILE:gyrochain>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(output.${case} PROPERTIES SKIP_RETURN_CODE 77 LABELS output)
endforeach()
