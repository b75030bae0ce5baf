# Pictures: the models' drawings, animation scenes and formats, `hybridgait animate` and the study
# report, checked in headless Chromium and with ffprobe (tools/install-deps installs both).
hybridgait_add_gtest(drawing_test SOURCES drawing_test.cc LIBS hybridgait::io hybridgait::models
                     hybridgait::cycles)
