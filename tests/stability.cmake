# `spanshade stability --quick` end to end: its JSON must hold every input family x method, no NaN or
# out-of-[0, 1] output, the stable recurrence below 1e-5 rad and direct evaluation below 1e-6
# (tools/report/check_stability_json.py). Properties only, no timing.
find_program(SPANSHADE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SPANSHADE_PYTHON3 AND TARGET spanshade_cli)
  add_test(NAME stability_cli_json
    COMMAND sh -c "${SPANSHADE_TEST_RUNNER} \"$0\" stability --quick --json \"$1\" >/dev/null && \"$2\" \"$3\" \"$1\""
      $<TARGET_FILE:spanshade_cli> ${CMAKE_CURRENT_BINARY_DIR}/stability_quick.json
      ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/report/check_stability_json.py)
  set_tests_properties(stability_cli_json PROPERTIES TIMEOUT 120)
endif()
