# The Python client (python/grainstorm) with pytest against a real grainstormd of this build, and
# its pip install from the checkout into a fresh environment. Label `python`.
if(TARGET grainstormd)
  add_test(NAME python.client
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python.client PROPERTIES
    LABELS python TIMEOUT 300
    ENVIRONMENT "GRAINSTORMD=$<TARGET_FILE:grainstormd>;GRAINSTORM_CLI=$<TARGET_FILE:grainstorm>")
endif()
