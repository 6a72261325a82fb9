# The Python module's tests (tests/python, pytest) and the Python example, against the module in
# build/python; only where the module is built (not under the sanitizers: CMakeLists.txt).
if(REARRANGE_PYTHON)
  add_test(NAME PythonApi
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME PythonExampleGeneratePlanSimulate
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/python/generate_plan_simulate.py
                   ${CMAKE_CURRENT_BINARY_DIR}/python-example)
  set_tests_properties(PythonApi PythonExampleGeneratePlanSimulate PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;REARRANGE_SCENES=${REARRANGE_SCENES};REARRANGE_CLI=$<TARGET_FILE:rearrange>;PYTHONDONTWRITEBYTECODE=1")
endif()
