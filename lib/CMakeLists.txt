# Layers in dependency order; each links only to layers before it in this list
# (docs/architecture.md). An `optimize` layer, between continuation and io, is not written yet.
set(HYBRIDGAIT_LAYERS core sim multibody poincare cycles continuation io)
foreach(layer IN LISTS HYBRIDGAIT_LAYERS)
  add_subdirectory(${layer})
endforeach()
