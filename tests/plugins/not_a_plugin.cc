// A shared library that is not a hybridgait plugin: it has no entry point hybridgait_plugin_v1.
extern "C" int not_a_hybridgait_plugin() { return 1; }
