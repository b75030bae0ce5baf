// Internal to the modelfile layer: what the parts of the model-file reader kept in their own files
// (joint_tree.cc, drawing_section.cc) use of the reader.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace hybridgait::modelfile_internal {

// Throws the reader's one-line InvalidArgument "FILE:LINE: key 'KEY': WHAT" (line of `node`, or 1).
[[noreturn]] void FailAt(const std::string& file, const toml::node* node, const std::string& key,
                         const std::string& what);

// What the reader's parts in other files (the joint tree, the drawing) need from it: its typed-value
// checks and the expressions of the file.
struct ReaderHooks {
  std::function<int(const toml::node&, const std::string& key)> expr;
  std::function<std::string(const toml::node&, const std::string& key)> name;
  std::function<std::string(const toml::node&, const std::string& key, const std::string& example)> string;
  std::function<void(const toml::table&, const std::string& path, const std::vector<std::string>& allowed)> check_keys;
  std::function<std::vector<const toml::table*>(const toml::table& root, const std::string& key)> tables;
  std::function<std::pair<const toml::node*, const toml::node*>(const toml::node&, const std::string& key)> pair;
  std::function<void(const std::string& name, const toml::node* where, const std::string& key)> declare;
};

}  // namespace hybridgait::modelfile_internal
