// Loading plugins (hybridgait/core/plugin.h) into a model registry: the host's side.
//
// A plugin is opened with dlopen (RTLD_NOW | RTLD_LOCAL: its symbols stay its own), its entry
// point's versions are checked before any of its C++ code runs, and its models are registered all
// together or not at all. A plugin is never unloaded (its models' code must outlive every model
// made from it). Every failure throws InvalidArgument with one line naming the file, the problem
// and the fix: a missing file, a file that is not a shared library, no entry point, a plugin
// built against another hybridgait version, a model name already registered.
#pragma once

#include <string>
#include <vector>

#include "hybridgait/core/registry.h"

namespace hybridgait {

// The environment variable of plugins to load: a colon-separated list of .so files and
// directories (each directory's *.so files, in name order).
inline constexpr const char* kPluginPathVariable = "HYBRIDGAIT_PLUGIN_PATH";

struct LoadedPlugin {
  std::string path;                 // the file, as given
  std::string name;                 // the plugin's own name
  std::vector<std::string> models;  // the models it registered, in its order
};

// Loads the plugin at `path` into `registry`. Loading a file again (the same file by its
// canonical path) into the same registry does nothing and returns the first load's result.
// `where`, if not empty, starts every message ("study.toml:3: plugins[0]").
LoadedPlugin LoadPlugin(const std::string& path, ModelRegistry* registry,
                        const std::string& where = "");

// The plugin files of a colon-separated list (empty entries skipped; a directory gives its *.so
// files in name order). Throws InvalidArgument for an entry that does not exist; `where` names
// the list in that message.
std::vector<std::string> PluginPathFiles(const std::string& list, const std::string& where);

// Loads every plugin of HYBRIDGAIT_PLUGIN_PATH (if set) into `registry`.
std::vector<LoadedPlugin> LoadPluginPath(ModelRegistry* registry);

}  // namespace hybridgait
