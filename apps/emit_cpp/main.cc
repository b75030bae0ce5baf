// hybridgait-emit-cpp FILE.toml --out DIR [--name PLUGIN]: writes DIR/<stem>.cc, the C++ source of
// a plugin of the model file's model (its expression graph as straight-line code, the file's text
// and the plugin's entry point; hybridgait/modelfile/generated_model.h). PLUGIN names the plugin in
// messages (default: the file's stem). Exit 2 with one line for bad arguments or a file the model
// loader refuses, 1 if the output cannot be written; the output is written whole or not at all.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

#include "hybridgait/core/errors.h"
#include "hybridgait/modelfile/generated_model.h"

namespace {

constexpr const char* kUsage = "usage: hybridgait-emit-cpp FILE.toml --out DIR [--name PLUGIN]";

int Fail(const std::string& message, int code) {
  std::cerr << "hybridgait-emit-cpp: " << message << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, out, name;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--out" || a == "--name") && i + 1 < argc) {
      (a == "--out" ? out : name) = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage << "\n";
      return 0;
    } else if (!a.empty() && a[0] != '-' && file.empty()) {
      file = a;
    } else {
      return Fail("unexpected argument '" + a + "'; " + kUsage, 2);
    }
  }
  if (file.empty() || out.empty()) return Fail(std::string("give the model file and --out; ") + kUsage, 2);
  const std::filesystem::path path(file);
  if (name.empty()) name = path.stem().string();
  std::string source;
  try {
    source = hybridgait::modelfile::EmitModelFilePlugin(file, name);
  } catch (const hybridgait::InvalidArgument& e) {
    return Fail(e.what(), 2);
  } catch (const std::exception& e) {
    return Fail(file + ": " + e.what(), 1);
  }
  const std::filesystem::path target = std::filesystem::path(out) / (path.stem().string() + ".cc");
  const std::filesystem::path partial = target.string() + ".partial";
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  {
    std::ofstream os(partial, std::ios::binary);
    os << source;
    os.close();
    if (!os) {
      std::filesystem::remove(partial, ec);
      return Fail("cannot write " + partial.string() + " (check the --out directory)", 1);
    }
  }
  std::filesystem::rename(partial, target, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    return Fail("cannot write " + target.string() + ": " + ec.message(), 1);
  }
  return 0;
}
