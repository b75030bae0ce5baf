#include "hybridgait/core/plugin_loader.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>
#include <utility>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/plugin.h"
#include "hybridgait/core/version.h"

namespace hybridgait {
namespace {

constexpr const char* kEntryPoint = "hybridgait_plugin_v1";
constexpr const char* kBuildHint =
    "build it with hybridgait_add_model() against this installation of hybridgait "
    "(docs/model_authors_guide.md)";

// The host's registrar: collects a plugin's models, which LoadPlugin then registers together.
class Registrar final : public PluginRegistrar {
 public:
  explicit Registrar(std::string origin) : origin_(std::move(origin)) {}
  virtual ~Registrar() = default;
  std::vector<ModelRegistration>& models() { return models_; }

 private:
  void Add(const std::string& name, ModelFactory factory, const ModelDrawing& drawing) override {
    models_.push_back({name, std::move(factory), drawing, origin_});
  }
  std::string origin_;
  std::vector<ModelRegistration> models_;
};

// The plugins loaded so far, by registry and canonical path.
struct Loaded {
  std::mutex mutex;
  std::map<std::pair<const ModelRegistry*, std::string>, LoadedPlugin> plugins;
};
Loaded& LoadedPlugins() {
  static Loaded* const loaded = new Loaded();  // never destroyed, as the plugins stay loaded
  return *loaded;
}

// Throws the one line of a refused plugin: "[WHERE: ]cannot load plugin 'FILE': PROBLEM; FIX".
struct Refusal {
  std::string start;
  [[noreturn]] void operator()(const std::string& problem, const std::string& fix) const {
    throw InvalidArgument(start + problem + "; " + fix);
  }
};

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace

LoadedPlugin LoadPlugin(const std::string& path, ModelRegistry* registry,
                        const std::string& where) {
  Require(registry != nullptr, "LoadPlugin: no registry given");
  const std::string prefix = where.empty() ? "" : where + ": ";
  const Refusal fail{prefix + "cannot load plugin '" + path + "': "};
  if (path.empty()) fail("the path is empty", "give the path of a plugin's .so file");
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) {
    fail("it does not exist", "give the path of a plugin's .so file; " + std::string(kBuildHint));
  }
  if (!std::filesystem::is_regular_file(st)) {
    fail(std::filesystem::is_directory(st) ? "it is a directory" : "it is not a regular file",
         "give the path of a plugin's .so file");
  }
  const std::string canonical = std::filesystem::canonical(path, ec).string();
  if (ec) fail("its path cannot be resolved (" + ec.message() + ")", "check the path");

  Loaded& loaded = LoadedPlugins();
  std::lock_guard<std::mutex> lock(loaded.mutex);
  const auto key = std::make_pair(static_cast<const ModelRegistry*>(registry), canonical);
  if (const auto it = loaded.plugins.find(key); it != loaded.plugins.end()) return it->second;

  // An absolute path, so that dlopen never searches the library path for it.
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* error = dlerror();
    fail("it is not a shared library that can be loaded (" +
             OneLine(error != nullptr ? error : "dlopen failed") + ")",
         kBuildHint);
  }
  // The handle is never closed: a plugin that ran its code stays loaded, as plugins do.
  void* symbol = dlsym(handle, kEntryPoint);
  if (symbol == nullptr) {
    fail("it is not a hybridgait plugin: it has no entry point " + std::string(kEntryPoint),
         "define one with HYBRIDGAIT_PLUGIN(name, register_function) "
         "(hybridgait/core/plugin.h) and " + std::string(kBuildHint));
  }
  HybridgaitPluginEntry entry = nullptr;
  static_assert(sizeof entry == sizeof symbol, "function and object pointers differ in size");
  std::memcpy(&entry, &symbol, sizeof entry);  // POSIX: dlsym's result may name a function
  const HybridgaitPluginInfo* info = entry();
  if (info == nullptr || info->hybridgait_version == nullptr) {
    fail("its entry point " + std::string(kEntryPoint) + " returned no plugin description",
         "define the entry point with HYBRIDGAIT_PLUGIN (hybridgait/core/plugin.h)");
  }
  if (info->abi_version != HYBRIDGAIT_PLUGIN_ABI_VERSION ||
      std::strcmp(info->hybridgait_version, HYBRIDGAIT_VERSION_STRING) != 0) {
    fail("it was built against hybridgait " + std::string(info->hybridgait_version) +
             " (plugin interface " + std::to_string(info->abi_version) + "), this is hybridgait " +
             HYBRIDGAIT_VERSION_STRING + " (plugin interface " +
             std::to_string(HYBRIDGAIT_PLUGIN_ABI_VERSION) + ")",
         "rebuild the plugin against this installation of hybridgait (find_package(hybridgait) "
         "and hybridgait_add_model)");
  }
  if (info->register_models == nullptr) {
    fail("its description has no registration function",
         "give HYBRIDGAIT_PLUGIN a function that registers the plugin's models");
  }
  LoadedPlugin result;
  result.path = path;
  result.name = info->name != nullptr ? info->name : "";
  Registrar registrar("plugin '" + path + "'");
  try {
    info->register_models(registrar);
  } catch (const std::exception& e) {
    fail("its registration function failed: " + OneLine(e.what()), "fix the plugin");
  }
  if (registrar.models().empty()) {
    fail("it registers no models", "call Register() in its registration function");
  }
  // Each model is made once here, so that a factory that fails or a model whose name is not the
  // one it is registered under is refused at load time instead of at its first use.
  for (const ModelRegistration& m : registrar.models()) {
    std::unique_ptr<HybridModel> model;
    try {
      if (m.factory) model = m.factory();
    } catch (const std::exception& e) {
      fail("making its model '" + m.name + "' failed: " + OneLine(e.what()), "fix the plugin");
    }
    if (!model) fail("its model '" + m.name + "' has no factory or made none", "fix the plugin");
    if (model->name() != m.name) {
      fail("it registers model '" + m.name + "' whose name() is '" + model->name() + "'",
           "register the model under its own name");
    }
    result.models.push_back(m.name);
  }
  try {
    registry->RegisterAll(std::move(registrar.models()));
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(prefix + "cannot load plugin '" + path + "': " + e.what());
  }
  loaded.plugins.emplace(key, result);
  return result;
}

std::vector<std::string> PluginPathFiles(const std::string& list, const std::string& where) {
  std::vector<std::string> files;
  size_t begin = 0;
  while (begin <= list.size()) {
    const size_t end = std::min(list.find(':', begin), list.size());
    const std::string entry = list.substr(begin, end - begin);
    begin = end + 1;
    if (entry.empty()) continue;
    std::error_code ec;
    if (std::filesystem::is_directory(entry, ec)) {
      std::vector<std::string> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(entry, ec)) {
        if (e.path().extension() == ".so" && e.is_regular_file(ec)) in_dir.push_back(e.path().string());
      }
      if (ec) {
        throw InvalidArgument(where + ": cannot list directory '" + entry + "' (" + ec.message() +
                              "); fix its permissions or remove it from the list");
      }
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (std::filesystem::exists(entry, ec)) {
      files.push_back(entry);
    } else {
      throw InvalidArgument(where + ": '" + entry +
                            "' does not exist; give plugin .so files or directories of them, "
                            "separated by ':'");
    }
  }
  return files;
}

std::vector<LoadedPlugin> LoadPluginPath(ModelRegistry* registry) {
  const char* value = std::getenv(kPluginPathVariable);
  std::vector<LoadedPlugin> out;
  if (value == nullptr) return out;
  for (const std::string& file : PluginPathFiles(value, kPluginPathVariable)) {
    out.push_back(LoadPlugin(file, registry, kPluginPathVariable));
  }
  return out;
}

}  // namespace hybridgait
