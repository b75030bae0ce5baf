# Layers in dependency order; each links only to layers before it in this list
# (docs/architecture.md).
set(HYBRIDGAIT_LAYERS core sim multibody modelfile poincare cycles continuation optimize scan io)
foreach(layer IN LISTS HYBRIDGAIT_LAYERS)
  add_subdirectory(${layer})
endforeach()
