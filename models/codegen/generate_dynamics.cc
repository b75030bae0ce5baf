// Build-time generator of the built-in models' multibody dynamics (multibody/generated.h), traced
// from the models' own kinematics (lib/multibody/codegen/trace.h, derivatives.h), for every
// mechanism listed below. Run by the build (models/CMakeLists.txt) with the output directory as
// its one argument; the files go to the build directory only:
// - generated_dynamics.cc: the Jet path of every mechanism (EvaluateDerivatives and
//   EvaluateWithContactsDerivatives), a source of the models' library;
// - generated_<stem>.inc, one per mechanism: its double path (Evaluate, EvaluateWithContacts,
//   ContactHeights), included by the translation unit that compiles the model's flow and guards
//   (its *_jacobians.cc, where ModelImpl is instantiated), so that the generated code inlines into
//   them (no call per right-hand side).
// Exit 1 with a one-line reason if a mechanism cannot be traced or a file cannot be written.
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

#include "hybridgait/multibody/codegen/generate.h"
#include "actuated_biped/actuated_biped.h"
#include "bounding_quadruped/bounding_quadruped.h"
#include "compass_gait/compass_gait.h"
#include "passive_biped/passive_biped.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: generate_dynamics OUTPUT_DIRECTORY\n";
    return 2;
  }
  std::ostringstream log;
  hybridgait::multibody::codegen::DynamicsGenerator generator("models/codegen/generate_dynamics.cc");
  try {
    generator.Add<hybridgait::passive_biped::StanceMechanism>(
        "hybridgait::passive_biped::StanceMechanism", "passive_biped_stance",
        "passive_biped/passive_biped.h", log);
    generator.Add<hybridgait::actuated_biped::StanceMechanism>(
        "hybridgait::actuated_biped::StanceMechanism", "actuated_biped_stance",
        "actuated_biped/actuated_biped.h", log);
    generator.Add<hybridgait::bounding_quadruped::Mechanism>(
        "hybridgait::bounding_quadruped::Mechanism", "bounding_quadruped",
        "bounding_quadruped/bounding_quadruped.h", log);
    generator.Add<hybridgait::compass_gait::StanceMechanism>(
        "hybridgait::compass_gait::StanceMechanism", "compass_gait_stance",
        "compass_gait/compass_gait.h", log);
  } catch (const std::exception& e) {
    std::cerr << "generate_dynamics: " << e.what() << "\n";
    return 1;
  }
  std::string error;
  if (!generator.Write(argv[1], &error)) {
    std::cerr << "generate_dynamics: " << error << "\n";
    return 1;
  }
  std::cout << log.str();
  return 0;
}
