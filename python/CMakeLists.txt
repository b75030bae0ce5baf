# The Python module `hybridgait` (pybind11): the C++ extension _hybridgait plus the pure-Python
# package around it (python/hybridgait/). In the build tree the package is assembled in
# ${CMAKE_CURRENT_BINARY_DIR}/hybridgait, so `PYTHONPATH=build/python python3 -c "import hybridgait"`
# works without installing; `cmake --install` puts it into HYBRIDGAIT_PYTHON_INSTALL_DIR.
#
# Linked to the library's job and study layers and the built-in models, not to the command line:
# the module runs the jobs the subcommands run (hybridgait/jobs/jobs.h), so its results are the
# command line's. src/python_model.cc: models written in Python.

set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(_package_dir ${CMAKE_CURRENT_BINARY_DIR}/hybridgait)
# NO_EXTRAS: no link-time optimization or stripping (they would cost CI time for nothing).
pybind11_add_module(_hybridgait MODULE NO_EXTRAS src/hybridgait_module.cc src/python_model.cc)
target_link_libraries(_hybridgait PRIVATE hybridgait::study hybridgait::models)
hybridgait_set_warnings(_hybridgait)
set_target_properties(_hybridgait PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_package_dir})

set(_package_files __init__.py __init__.pyi py.typed _errors.py _native.py _kwargs.py _models.py
                   _results.py _calls.py _python_model.py)
foreach(f IN LISTS _package_files)
  configure_file(hybridgait/${f} ${_package_dir}/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package: relative to CMAKE_INSTALL_PREFIX unless absolute.
# The default is the directory the interpreter searches under /usr/local (Debian: dist-packages).
if(Python3_SITEARCH MATCHES "dist-packages")
  set(_site dist-packages)
else()
  set(_site site-packages)
endif()
set(HYBRIDGAIT_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_site}"
    CACHE STRING "Where cmake --install puts the Python package hybridgait (relative to the prefix)")
install(TARGETS _hybridgait LIBRARY DESTINATION ${HYBRIDGAIT_PYTHON_INSTALL_DIR}/hybridgait
        COMPONENT python)
foreach(f IN LISTS _package_files)
  install(FILES hybridgait/${f} DESTINATION ${HYBRIDGAIT_PYTHON_INSTALL_DIR}/hybridgait
          COMPONENT python)
endforeach()
