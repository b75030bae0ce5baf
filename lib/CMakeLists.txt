# Layers in dependency order; each links only to layers before it in this list (DESIGN.md).
set(HYBRIDGAIT_LAYERS core sim multibody poincare cycles continuation optimize io)
foreach(layer IN LISTS HYBRIDGAIT_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
