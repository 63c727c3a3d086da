# docs/MATH.md's analytic tables must be what tools/report/math_tables.py prints from their formulas
# (float64, standard library only), so the document cannot drift from the closed forms it quotes.
find_program(SPANSHADE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SPANSHADE_PYTHON3)
  add_test(NAME math_doc_tables
    COMMAND ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/report/math_tables.py
            --check ${PROJECT_SOURCE_DIR}/docs/MATH.md)
  set_tests_properties(math_doc_tables PROPERTIES TIMEOUT 120)
endif()
