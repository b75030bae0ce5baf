# Layers in dependency order; each links only to layers before it in this list
# (docs/architecture.md; tests/layers checks the includes against this order).
set(HYBRIDGAIT_LAYERS core sim multibody modelfile poincare cycles continuation optimize scan
                      text results pictures jobs study)
set(HYBRIDGAIT_LAYERS ${HYBRIDGAIT_LAYERS} PARENT_SCOPE)
foreach(layer IN LISTS HYBRIDGAIT_LAYERS)
  add_subdirectory(${layer})
endforeach()
add_subdirectory(io)  # hybridgait::io: the five upper layers under one name
