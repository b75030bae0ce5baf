// [[conditions]] of a model file: conditions coupling parameters, checked when parameters are set.
#include "parameter_conditions.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "hybridgait/core/errors.h"

namespace hybridgait::modelfile_internal {

void ReadConditions(const toml::table& root, const std::string& file, ModelEquations* eq,
                    const ReaderHooks& hooks) {
  const auto tables = hooks.tables(root, "conditions");
  for (size_t c = 0; c < tables.size(); ++c) {
    const toml::table& t = *tables[c];
    const std::string path = "conditions[" + std::to_string(c) + "]";
    hooks.check_keys(t, path, {"name", "holds", "fix", "description"});
    ModelEquations::Condition cond;
    const toml::node* name = t.get("name");
    if (name == nullptr) FailAt(file, &t, path + ".name", "missing; name the condition, e.g. name = \"foot_within_leg\"");
    cond.name = hooks.name(*name, path + ".name");
    for (const auto& prev : eq->conditions) {
      if (prev.name == cond.name) FailAt(file, name, path + ".name", "condition '" + cond.name + "' is declared twice; give each its own name");
    }
    const toml::node* holds = t.get("holds");
    if (holds == nullptr) FailAt(file, &t, path + ".holds", "missing; write what must hold, e.g. holds = \"rFoot <= l_0\"");
    cond.text = hooks.string(*holds, path + ".holds", "rFoot <= l_0");
    cond.node = hooks.expr(*holds, path + ".holds");
    // Of the parameters only: a condition on the state is an event or a guard, not a domain.
    for (int i = 0; i < eq->num_inputs(); ++i) {
      const bool parameter = i >= eq->InputOfP(0) && i < eq->InputOfP(0) + eq->p.size();
      if (!eq->graph.DependsOn(cond.node, i)) continue;
      if (!parameter) {
        const std::string what = i == 0 ? "the time t"
                                 : i < eq->InputOfZ(0) ? "the state '" + eq->y[i - eq->InputOfY(0)].name + "'"
                                                       : "the discrete state '" + eq->z[i - eq->InputOfZ(0)].name + "'";
        FailAt(file, holds, path + ".holds", "depends on " + what + "; a condition couples parameters only, write it in terms of parameters");
      }
      cond.parameters.push_back(i - eq->InputOfP(0));
    }
    if (const toml::node* fix = t.get("fix")) cond.fix = hooks.string(*fix, path + ".fix", "keep rFoot at most l_0");
    if (const toml::node* d = t.get("description")) hooks.string(*d, path + ".description", "the foot fits the leg");
    eq->conditions.push_back(cond);
  }
  if (eq->conditions.empty()) return;
  std::vector<int> nodes;
  for (const auto& cond : eq->conditions) nodes.push_back(cond.node);
  const Program program(eq->graph, nodes);
  const Eigen::VectorXd p = eq->p.Defaults();
  try {
    CheckConditions(*eq, program, p.data());
  } catch (const InvalidArgument& e) {
    FailAt(file, root.get("conditions"), "conditions", std::string("the default parameters break a condition: ") + e.what());
  }
}

void CheckConditions(const ModelEquations& eq, const Program& program, const double* p) {
  std::vector<double> in(static_cast<size_t>(eq.num_inputs()), 0.0), v(static_cast<size_t>(eq.graph.size()));
  for (int i = 0; i < eq.p.size(); ++i) in[static_cast<size_t>(eq.InputOfP(i))] = p[i];
  program.Run(in.data(), v.data());
  for (const auto& cond : eq.conditions) {
    const double holds = v[static_cast<size_t>(cond.node)];
    if (holds != 0 && !std::isnan(holds)) continue;
    std::ostringstream values;
    for (size_t k = 0; k < cond.parameters.size(); ++k) {
      values << (k ? ", " : "") << eq.p[cond.parameters[k]].name << " = " << p[cond.parameters[k]];
    }
    throw InvalidArgument("the parameters of model " + eq.name + " break its condition '" + cond.name + "' (" +
                          cond.text + ") at " + (cond.parameters.empty() ? std::string("these values") : values.str()) + "; " +
                          (cond.fix.empty() ? "choose parameters for which " + cond.text + " holds" : cond.fix));
  }
}

}  // namespace hybridgait::modelfile_internal
