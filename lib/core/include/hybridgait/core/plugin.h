// Plugins: models compiled outside hybridgait, in a shared library that a hybridgait program loads
// at run time (`--plugin FILE.so`, HYBRIDGAIT_PLUGIN_PATH, a study's `plugins`, Python's
// `load_plugin`; the loader is hybridgait/core/plugin_loader.h).
//
// A plugin is built against an installed hybridgait with the CMake function
// hybridgait_add_model(TARGET sources...) (docs/model_authors_guide.md) and defines, in one of
// its sources, the entry point with HYBRIDGAIT_PLUGIN:
//
//   #include "hybridgait/core/plugin.h"
//   void RegisterModels(hybridgait::PluginRegistrar& models) {
//     models.Register("my_walker", [] { return std::make_unique<MyWalker>(); }, MyWalkerDrawing());
//   }
//   HYBRIDGAIT_PLUGIN("my_walker", RegisterModels)
//
// The entry point is one C function, hybridgait_plugin_v1, returning a HybridgaitPluginInfo: the
// plugin interface's version (HYBRIDGAIT_PLUGIN_ABI_VERSION), the hybridgait version the plugin
// was compiled against and its registration function. The loader reads the two versions before it
// calls any of the plugin's C++ code and refuses a plugin of another hybridgait version: the
// classes a model derives from (HybridModel, ModelImpl) must be the host's own, byte for byte.
//
// The plugin registers its models with the PluginRegistrar the host passes in, whose code is the
// host's: the plugin has its own copy of hybridgait's static libraries (and so of every static
// object in them), and a model registered in the plugin's copy of a registry would be lost.
#pragma once

#include <string>
#include <utility>

#include "hybridgait/core/drawing.h"
#include "hybridgait/core/registry.h"
#include "hybridgait/core/version.h"

// The version of the entry point's interface (HybridgaitPluginInfo); the entry point's name ends
// in it, so that a loader of another interface does not find it.
#define HYBRIDGAIT_PLUGIN_ABI_VERSION 1

namespace hybridgait {

// The host's registry as a plugin sees it. The host implements it; its member function runs
// in the host. Models registered by one plugin are added together when the registration function
// returns, or none of them if one cannot be (a name already taken).
class PluginRegistrar {
 public:
  // Registers model `name`, made by `factory` (and drawn by `drawing`, if it has a `draw`). The
  // factory's models must report `name` as their name().
  void Register(const std::string& name, ModelFactory factory, const ModelDrawing& drawing = {}) {
    Add(name, std::move(factory), drawing);
  }

 protected:
  ~PluginRegistrar() = default;

 private:
  virtual void Add(const std::string& name, ModelFactory factory, const ModelDrawing& drawing) = 0;
};

}  // namespace hybridgait

extern "C" {

// What a plugin's entry point returns. The first two members keep their types and places in every
// version of the interface, so that any loader can read them.
struct HybridgaitPluginInfo {
  int abi_version;                 // HYBRIDGAIT_PLUGIN_ABI_VERSION the plugin was compiled with
  const char* hybridgait_version;  // HYBRIDGAIT_VERSION_STRING the plugin was compiled against
  const char* name;                // the plugin's name, for messages
  void (*register_models)(hybridgait::PluginRegistrar& registrar);
};

// The entry point's type; its name is "hybridgait_plugin_v1".
typedef const HybridgaitPluginInfo* (*HybridgaitPluginEntry)(void);

}  // extern "C"

// Defines the plugin's entry point: `plugin_name` (a string) names the plugin in messages,
// `register_function` is a void(hybridgait::PluginRegistrar&) that registers its models. Use it
// once per plugin, at global scope. The entry point is the only symbol the plugin exports
// (hybridgait_add_model compiles and links plugins with hidden visibility).
#define HYBRIDGAIT_PLUGIN(plugin_name, register_function)                                    \
  extern "C" __attribute__((visibility("default"))) const HybridgaitPluginInfo*            \
  hybridgait_plugin_v1(void) {                                                              \
    static const HybridgaitPluginInfo info{HYBRIDGAIT_PLUGIN_ABI_VERSION,                   \
                                           HYBRIDGAIT_VERSION_STRING, plugin_name,          \
                                           &register_function};                             \
    return &info;                                                                           \
  }
