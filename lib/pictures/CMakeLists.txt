# pictures: the shared plot style (plot.h), branch plots, sweep / basin / orbit-diagram pictures,
# animations of a gait (scene, SVG / HTML / RGB frames, ffmpeg encoding) and the study report page.
hybridgait_add_layer(pictures
  SOURCES src/plot.cc src/branch_svg.cc src/scan_pictures.cc src/report.cc src/animation_scene.cc
          src/animation_output.cc src/animation_write.cc src/curve_svg.cc
          src/objective_svg.cc
  PUBLIC_DEPENDS hybridgait::results)
