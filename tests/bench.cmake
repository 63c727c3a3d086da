# `spanshade bench` end to end on a small procedural mesh (one round, a few seconds): its JSON must be
# complete (tools/report/check_bench_json.py). No timing is looked at. 128x128 frames: the three default scene sets
# at 512x512 took 270 s in the Debug + ASan build (two ISAs); CI's bench job runs the 512x512 quick bench.
find_program(SPANSHADE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SPANSHADE_PYTHON3 AND TARGET spanshade_cli AND TARGET spanshade_raster)
  add_test(NAME bench_cli_json
    COMMAND sh -c "${SPANSHADE_TEST_RUNNER} \"$0\" bench --quick --size 128 --mesh procedural:icosphere-320 --rounds 1 --frame-rounds 1 --json \"$1\" >/dev/null && \"$2\" \"$3\" --bench \"$1\""
      $<TARGET_FILE:spanshade_cli> ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json
      ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/report/check_bench_json.py)
  set_tests_properties(bench_cli_json PROPERTIES TIMEOUT 300 FIXTURES_SETUP bench_smoke_json)
  # BENCHMARKS.md's layout from that JSON (tools/report/check_benchmarks_md.py): the main file under 250 lines,
  # summary first, machine last, every appendix written, linked and linking back. The JSON stands in for the
  # high-resolution run too, so that section's code runs.
  add_test(NAME benchmarks_md_layout
    COMMAND sh -c "\"$0\" \"$1\" --bench \"$3\" --hires \"$3\" --isa-loops-skipped test -o \"$4\" >/dev/null && \"$0\" \"$2\" \"$4\""
      ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/report/make_benchmarks_md.py
      ${PROJECT_SOURCE_DIR}/tools/report/check_benchmarks_md.py ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json
      ${CMAKE_CURRENT_BINARY_DIR}/benchmarks_md/BENCHMARKS.md)
  set_tests_properties(benchmarks_md_layout PROPERTIES FIXTURES_REQUIRED bench_smoke_json)
  # --size replaces the frame sizes (the report's high-resolution run uses it).
  add_test(NAME bench_cli_size
    COMMAND sh -c "${SPANSHADE_TEST_RUNNER} \"$0\" bench --quick --size 96 --isa scalar --mesh procedural:icosphere-320 --rounds 1 --frame-rounds 1 --json \"$1\" >/dev/null && grep -q '\"width\": 96' \"$1\""
      $<TARGET_FILE:spanshade_cli> ${CMAKE_CURRENT_BINARY_DIR}/bench_size.json)
  add_test(NAME bench_cli_bad_size COMMAND spanshade_cli bench --size 8)  # a target name: a cross build runs it emulated
  set_tests_properties(bench_cli_bad_size PROPERTIES WILL_FAIL TRUE)
  # Scene options: without --light the JSON holds the default scene sets (directional, point with a local viewer,
  # point+point+spot with a local viewer); one --light/--viewer scene replaces them; a bad one is an error.
  add_test(NAME bench_cli_scenes
    COMMAND sh -c "for run in default spot; do if [ $run = default ]; then scene=; want=dir/infinite,point/local,point+point+spot/local; else scene='--light spot:0,2,0:0,-1,0:40:2'; want=spot/infinite; fi; ${SPANSHADE_TEST_RUNNER} \"$0\" bench --quick --size 64 --isa scalar --mesh procedural:icosphere-320 --rounds 1 --frame-rounds 1 $scene --json \"$1.$run.json\" >/dev/null && \"$2\" \"$3\" --bench \"$1.$run.json\" --scenes $want || exit 1; done"
      $<TARGET_FILE:spanshade_cli> ${CMAKE_CURRENT_BINARY_DIR}/bench_scenes
      ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/report/check_bench_json.py)
  set_tests_properties(bench_cli_scenes PROPERTIES TIMEOUT 300)
  add_test(NAME bench_cli_bad_light COMMAND spanshade_cli bench --light point:1,2)
  set_tests_properties(bench_cli_bad_light PROPERTIES WILL_FAIL TRUE)
  add_test(NAME bench_cli_bad_viewer COMMAND spanshade_cli bench --viewer far)
  set_tests_properties(bench_cli_bad_viewer PROPERTIES WILL_FAIL TRUE)
endif()
