# The Python module `rearrange` (docs/python.md): the compiled extension `_rearrange` and the
# package's Python files, laid out in build/python/rearrange so that PYTHONPATH=build/python
# imports it, and installed into the prefix's Python path. Its data (the robot models) is found
# relative to the package's own folder (_layout.py), so an installed prefix may be moved.
include(GNUInstallDirs)

# NO_EXTRAS: no link-time optimisation of the thin binding layer (the work is in the libraries);
# the hidden visibility pybind11 asks for is set below.
pybind11_add_module(_rearrange MODULE NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  src/keywords.cpp
  src/picture.cpp
  src/tabletop.cpp
  src/lattice.cpp
  src/bench.cpp
)
target_include_directories(_rearrange PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(_rearrange PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(_rearrange PRIVATE rearrange::bench rearrange::planner rearrange::render rearrange::sim rearrange::robots
                                         Threads::Threads)
target_compile_definitions(_rearrange PRIVATE REARRANGE_VERSION="${PROJECT_VERSION}")

set(REARRANGE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/rearrange)
set_target_properties(_rearrange PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${REARRANGE_PYTHON_PACKAGE_DIR})
set(REARRANGE_PYTHON_FILES rearrange/__init__.py rearrange/lattice.py rearrange/bench.py)
foreach(f ${REARRANGE_PYTHON_FILES})
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the prefix: the interpreter's own
# site-packages relative to its prefix (lib/python3/dist-packages on Debian), so that
# PYTHONPATH=PREFIX/<this> imports the installed module (and a prefix of /usr needs nothing).
if(NOT DEFINED REARRANGE_INSTALL_PYTHONDIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.prefix)"
                  OUTPUT_VARIABLE python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(RELATIVE_PATH python_dir "${python_prefix}" "${Python3_SITEARCH}")
  if(NOT python_prefix OR python_dir MATCHES "^\\.\\.")
    set(python_dir "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(REARRANGE_INSTALL_PYTHONDIR "${python_dir}" CACHE STRING
      "Where the Python package is installed, relative to the prefix")
endif()

# _layout.py: the data folder relative to the package folder, one for each tree
function(rearrange_python_layout out package_dir data_dir)
  file(RELATIVE_PATH REARRANGE_DATA_RELATIVE "${package_dir}" "${data_dir}")
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/rearrange/_layout.py.in ${out} @ONLY)
endfunction()
rearrange_python_layout(${REARRANGE_PYTHON_PACKAGE_DIR}/_layout.py ${REARRANGE_PYTHON_PACKAGE_DIR}
                        ${CMAKE_BINARY_DIR}/share/rearrange)
if(IS_ABSOLUTE "${REARRANGE_INSTALL_PYTHONDIR}")
  rearrange_python_layout(${CMAKE_CURRENT_BINARY_DIR}/install/_layout.py
                          ${REARRANGE_INSTALL_PYTHONDIR}/rearrange
                          ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/rearrange)
else()
  # both relative to the prefix, so the relation holds wherever the prefix is (or is moved)
  rearrange_python_layout(${CMAKE_CURRENT_BINARY_DIR}/install/_layout.py
                          /prefix/${REARRANGE_INSTALL_PYTHONDIR}/rearrange
                          /prefix/${CMAKE_INSTALL_DATADIR}/rearrange)
endif()

install(TARGETS _rearrange LIBRARY DESTINATION ${REARRANGE_INSTALL_PYTHONDIR}/rearrange)
install(FILES ${REARRANGE_PYTHON_FILES} ${CMAKE_CURRENT_BINARY_DIR}/install/_layout.py
        DESTINATION ${REARRANGE_INSTALL_PYTHONDIR}/rearrange)
