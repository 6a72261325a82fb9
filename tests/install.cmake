# Install, move, use (issue 13). Release builds only: a sanitizer or debug build's libraries
# carry compiler flags and source paths that a consumer's program does not.
find_program(REARRANGE_BASH_FOR_INSTALL bash)
if(REARRANGE_BASH_FOR_INSTALL AND NOT REARRANGE_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "^(Release|MinSizeRel)$")
  set(python_args)
  if(REARRANGE_PYTHON)
    set(python_args ${Python3_EXECUTABLE} ${REARRANGE_INSTALL_PYTHONDIR})  # the installed module too
  endif()
  add_test(NAME InstallMoveAndBuildAgainstThePackage
           COMMAND ${REARRANGE_BASH_FOR_INSTALL} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${python_args})
  set_tests_properties(InstallMoveAndBuildAgainstThePackage PROPERTIES TIMEOUT 600)
endif()
