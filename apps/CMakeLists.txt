if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hybridgait/CMakeLists.txt)
  add_subdirectory(hybridgait)
endif()
