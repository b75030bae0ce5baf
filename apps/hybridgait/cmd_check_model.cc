// hybridgait check-model MODEL [--json]: the model contract's checks (hybridgait/poincare/
// model_check.h) on a built-in model, a model file or a plugin's model (--plugin FILE.so), each
// passed, failed (with the failure and its fix) or skipped. Exit 0 when none fails, 3 when one
// does, 2 for a model that cannot be made (an unknown name, a bad file or plugin).
#include <iostream>

#include "builtin_models.h"
#include "common.h"
#include "hybridgait/poincare/model_check.h"
#include "hybridgait/text/json.h"

namespace hybridgait::cli::cmd_check_model {
namespace {

struct Options {
  std::string model;
  bool json = false;
};

int Run(const Options& o, const RunControl& control) {
  const std::unique_ptr<HybridModel> model = Models().Create(o.model);  // may throw
  if (control.check_only) return kExitSuccess;
  const std::vector<ModelCheckResult> results = CheckModel(*model);
  int failed = 0;
  for (const ModelCheckResult& r : results) failed += r.failed() ? 1 : 0;

  if (o.json || control.document) {
    Json checks = Json::array();
    for (const ModelCheckResult& r : results) {
      Json c{{"name", r.name}, {"title", r.title},
             {"status", kModelCheckStatuses.Name(r.status)}};
      if (!r.message.empty()) c["message"] = r.message;
      if (!r.fix.empty()) c["fix"] = r.fix;
      checks.push_back(std::move(c));
    }
    Json doc{{"model", model->name()},
             {"passed", failed == 0},
             {"failed", failed},
             {"checks", std::move(checks)}};
    if (control.document) {
      *control.document = std::move(doc);
    } else {
      PrintJson(doc);
    }
  } else {
    std::cout << "check-model " << model->name() << ": " << results.size() << " checks, "
              << failed << " failed\n";
    std::vector<std::vector<std::string>> rows;
    for (const ModelCheckResult& r : results) {
      rows.push_back({kModelCheckStatuses.Name(r.status), r.name, r.title});
    }
    std::cout << FormatTable(rows);
    for (const ModelCheckResult& r : results) {
      if (r.failed()) {
        std::cout << "\n" << r.name << " failed: " << r.message << "\n  fix: " << r.fix << "\n";
      } else if (r.status == ModelCheckStatus::kSkipped) {
        std::cout << "\n" << r.name << " skipped: " << r.message << "\n";
      }
    }
  }
  if (failed == 0) return kExitSuccess;
  std::string names;
  for (const ModelCheckResult& r : results) {
    if (r.failed()) names += (names.empty() ? "" : ", ") + r.name;
  }
  std::cerr << "hybridgait check-model: " << failed << " of " << results.size()
            << " checks failed for " << model->name() << ": " << names << "\n";
  return kExitNumerical;
}

}  // namespace

void Register(CLI::App& parent, CommandList& commands) {
  const auto [app, o] = commands.Add(parent, "check-model",
                                     "Check a model against the model contract: layouts, "
                                     "defaults, exact derivatives, jump maps, events, one stride",
                                     Run);
  app->add_option("MODEL", o->model,
                  "A model name (built in or from --plugin) or a model file FILE.toml")
      ->required();
  AddJsonFlag(app, &o->json);
}

}  // namespace hybridgait::cli::cmd_check_model
