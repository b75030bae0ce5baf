# Ceres' sparse-algebra chain (SuiteSparse, CXSparse, LAPACK, BLAS) from its static archives.
#
# Debian's Ceres is a static library whose imported target lists SuiteSparse, CXSparse and the
# ATLAS LAPACK/BLAS as shared libraries. hybridgait uses Ceres' dense solvers only, but every program
# that links Ceres then loads those 11 shared libraries at start-up, and the dynamic loader
# relocates and resolves their symbols before main: about a fifth of the instructions of
# `hybridgait models` (BENCHMARKS.md, "Start-up"). Linked from their archives, only the objects
# Ceres references are taken and nothing is loaded or resolved at run time.
#
# hybridgait_link_ceres_deps_statically() rewrites Ceres' imported target so that an executable
# whose property HYBRIDGAIT_LINK_CERES_ARCHIVES is on (the command line, apps/hybridgait) links the
# archives beside those shared libraries (or beside the files they link to) instead, after checking
# that a program using the chain links that way; if an archive is missing or the check fails,
# nothing changes. Everything else keeps the shared libraries: the test programs (each link would
# take about 0.2 s longer, for a start-up that no test measures) and the Python module (a shared
# object, and the archives are not position-independent).
# HYBRIDGAIT_STATIC_CERES_DEPS=OFF keeps them shared.

option(HYBRIDGAIT_STATIC_CERES_DEPS
       "Link Ceres' SuiteSparse/CXSparse/LAPACK/BLAS chain from static archives where installed" ON)

set(_hybridgait_so "\\.so(\\.[0-9]+)*$")  # a shared library's file name ends so

# The archive for the shared library `so` (a path), in `out`; empty if there is none.
function(_hybridgait_archive_for so out)
  set(${out} "" PARENT_SCOPE)
  if(NOT so MATCHES "${_hybridgait_so}" OR NOT EXISTS "${so}")
    return()
  endif()
  file(REAL_PATH "${so}" real)
  foreach(path IN ITEMS "${so}" "${real}")
    get_filename_component(dir "${path}" DIRECTORY)
    get_filename_component(name "${path}" NAME)
    string(REGEX REPLACE "${_hybridgait_so}" ".a" name "${name}")
    if(EXISTS "${dir}/${name}")
      set(${out} "${dir}/${name}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

function(hybridgait_link_ceres_deps_statically)
  if(NOT HYBRIDGAIT_STATIC_CERES_DEPS OR NOT TARGET Ceres::ceres)
    return()
  endif()
  get_target_property(ceres_type Ceres::ceres TYPE)
  if(NOT ceres_type STREQUAL "STATIC_LIBRARY")
    return()  # a shared Ceres loads its own dependencies
  endif()
  # The shared libraries the archives need that have no archive (the .so files named them).
  find_library(_hybridgait_metis NAMES metis libmetis.so.5)
  if(NOT _hybridgait_metis)
    message(STATUS "hybridgait: Ceres' dependencies stay shared (no METIS library found)")
    return()
  endif()
  set(extras ${_hybridgait_metis} gomp gfortran)

  # The shared libraries in link order: the SuiteSparse and CXSparse targets Ceres names (SPQR
  # before the CHOLMOD it calls, the SuiteSparse libraries CHOLMOD calls, their configuration
  # library last), then the LAPACK and BLAS libraries Ceres names by path, in its order.
  set(shared)
  foreach(t IN ITEMS SuiteSparse::SPQR SuiteSparse::CHOLMOD SuiteSparse::AMD SuiteSparse::CAMD
                     SuiteSparse::CCOLAMD SuiteSparse::COLAMD SuiteSparse::Config CXSparse::CXSparse)
    if(TARGET ${t})
      get_target_property(loc ${t} IMPORTED_LOCATION)
      list(APPEND shared "${loc}")
    endif()
  endforeach()
  get_target_property(items Ceres::ceres INTERFACE_LINK_LIBRARIES)
  foreach(item IN LISTS items)
    if(IS_ABSOLUTE "${item}" AND item MATCHES "${_hybridgait_so}")
      list(APPEND shared "${item}")
    endif()
  endforeach()
  # ... and their archives.
  set(archives)
  foreach(so IN LISTS shared)
    _hybridgait_archive_for("${so}" archive)
    if(NOT archive)
      message(STATUS "hybridgait: Ceres' dependencies stay shared (no archive for ${so})")
      return()
    endif()
    list(APPEND archives ${archive})
  endforeach()

  # Does a program that pulls the chain's objects (CHOLMOD's analysis with METIS, SPQR, CXSparse,
  # LAPACK) link with the archives in Ceres' order?
  list(REMOVE_DUPLICATES archives)
  include(CheckCXXSourceCompiles)
  include(CMakePushCheckState)
  cmake_push_check_state(RESET)
  set(CMAKE_REQUIRED_LIBRARIES ${archives} ${archives} ${extras} Threads::Threads rt)
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_compiles([[
    extern "C" {
    void* cholmod_analyze(void*, void*);
    void* SuiteSparseQR_C_factorize(int, double, void*, void*);
    void* cs_di_sqr(int, const void*, int);
    void dgetrf_(const int*, const int*, double*, const int*, int*, int*);
    }
    int main(int argc, char**) {
      return argc > 100 ? static_cast<int>(reinterpret_cast<long>(&cholmod_analyze) +
                                           reinterpret_cast<long>(&SuiteSparseQR_C_factorize) +
                                           reinterpret_cast<long>(&cs_di_sqr) +
                                           reinterpret_cast<long>(&dgetrf_)) : 0;
    }]] _hybridgait_ceres_archives_link)
  cmake_pop_check_state()
  if(NOT _hybridgait_ceres_archives_link)
    message(STATUS "hybridgait: Ceres' dependencies stay shared (a program does not link with "
                   "their archives)")
    return()
  endif()

  # Executables whose HYBRIDGAIT_LINK_CERES_ARCHIVES property is on link the archives (in a link
  # interface, TARGET_PROPERTY reads the target being linked); all others keep the shared libraries.
  set(exe "$<BOOL:$<TARGET_PROPERTY:HYBRIDGAIT_LINK_CERES_ARCHIVES>>")
  set(chain_targets SuiteSparse::CHOLMOD SuiteSparse::SPQR CXSparse::CXSparse)
  set(new_items)
  set(inserted FALSE)
  foreach(item IN LISTS items)
    set(in_chain FALSE)
    if(IS_ABSOLUTE "${item}" AND item MATCHES "${_hybridgait_so}")
      set(in_chain TRUE)
    endif()
    foreach(t IN LISTS chain_targets)
      if(item STREQUAL t OR item STREQUAL "$<LINK_ONLY:${t}>")
        set(in_chain TRUE)
      endif()
    endforeach()
    if(NOT in_chain)
      list(APPEND new_items "${item}")
      continue()
    endif()
    if(NOT inserted)
      foreach(a IN LISTS archives extras ITEMS rt)
        list(APPEND new_items "$<${exe}:${a}>")
      endforeach()
      set(inserted TRUE)
    endif()
    list(APPEND new_items "$<$<NOT:${exe}>:${item}>")
  endforeach()
  set_property(TARGET Ceres::ceres PROPERTY INTERFACE_LINK_LIBRARIES "${new_items}")
  message(STATUS "hybridgait: the command line links Ceres' SuiteSparse, CXSparse, LAPACK and BLAS "
                 "from their archives")
endfunction()
