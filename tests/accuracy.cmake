# `spanshade accuracy --positional-only --quick` end to end: point lights with a local viewer on the adversarial
# families (light close to the surface, grazing views, spans through the highlight) for every positional method;
# the command exits 1 if adaptive exceeds its tolerance anywhere. The full sweep (10^6 spans per method and
# material) is `spanshade accuracy` without --quick.
if(TARGET spanshade_cli)
  add_test(NAME accuracy_cli_positional
    COMMAND sh -c "${SPANSHADE_TEST_RUNNER} \"$0\" accuracy --positional-only --quick >/dev/null"
      $<TARGET_FILE:spanshade_cli>)
  set_tests_properties(accuracy_cli_positional PROPERTIES TIMEOUT 120)
endif()
