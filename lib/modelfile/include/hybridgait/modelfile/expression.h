// The expression language of model files and its graph.
//
// An expression is text such as "a*sin(theta) + l^2/2" over numbers, names, + - * / ^, unary minus,
// the functions sin cos tan exp log sqrt atan2 abs min max, if(c, a, b) and the comparisons
// < <= > >= == != (1 where true, 0 where false). It is parsed once into an expression graph: a
// directed acyclic graph of nodes in which equal subexpressions are one node (hash-consing) and
// constant subexpressions are folded. The graph differentiates its nodes symbolically
// (Graph::Derivative), so a model file's mass matrix, Coriolis and centrifugal terms and contact
// Jacobians come from its body positions alone.
//
// Evaluation (Program) runs a list of the nodes that some outputs need, in dependency order, over
// any scalar the model layer uses (double and ceres::Jet<double, N>), into a caller-provided
// buffer: no allocation, no name lookup.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/scalar.h"

namespace hybridgait::modelfile {

enum class Op : std::uint8_t {
  kConstant,  // value
  kInput,     // inputs[index]
  kAdd, kSub, kMul, kDiv, kPow, kAtan2, kMin, kMax,  // binary
  kLess, kLessEqual, kGreater, kGreaterEqual, kEqual, kNotEqual,  // 1 or 0
  kNeg, kSin, kCos, kTan, kExp, kLog, kSqrt, kAbs, kSign,  // unary
  kIf,  // a != 0 ? b : c
};

struct Node {
  Op op = Op::kConstant;
  int a = -1, b = -1, c = -1;  // operands (node ids, smaller than this node's)
  double value = 0;            // kConstant
  int index = -1;              // kInput
};

// A malformed expression: `column` (1-based) is where in the text the problem lies.
class ExpressionError : public InvalidArgument {
 public:
  ExpressionError(const std::string& message, int column)
      : InvalidArgument(message), column_(column) {}
  int column() const { return column_; }

 private:
  int column_;
};

class Graph {
 public:
  int size() const { return static_cast<int>(nodes_.size()); }
  const Node& node(int id) const { return nodes_[static_cast<size_t>(id)]; }

  int Constant(double value);
  int Input(int index);
  // A node of operation `op` (simplified: constants folded, x + 0, x * 1, x * 0, --x, ...).
  int Make(Op op, int a, int b = -1, int c = -1);
  int Add(int a, int b) { return Make(Op::kAdd, a, b); }
  int Sub(int a, int b) { return Make(Op::kSub, a, b); }
  int Mul(int a, int b) { return Make(Op::kMul, a, b); }
  int Div(int a, int b) { return Make(Op::kDiv, a, b); }
  int Neg(int a) { return Make(Op::kNeg, a); }

  // d(node)/d(inputs[index]), symbolic (memoised). Comparisons and sign have derivative zero,
  // if(c, a, b) has if(c, da, db): differentiable almost everywhere.
  int Derivative(int node, int index);
  // Whether `node` is the constant `value`.
  bool IsConstant(int node, double value) const;
  // Whether `node` depends on inputs[index].
  bool DependsOn(int node, int index) const;

 private:
  int Intern(const Node& n);
  std::vector<Node> nodes_;
  std::map<std::tuple<int, int, int, int, std::uint64_t, int>, int> interned_;
  std::map<std::pair<int, int>, int> derivatives_;
};

// Names an expression may use: returns the node of `name`, or -1 if it is unknown. May throw
// (a definition that fails to parse, a cycle of definitions).
using NameResolver = std::function<int(const std::string& name)>;

// Parses `text` into `graph`; returns the node. Throws ExpressionError (with the column) on a
// syntax error or an unknown name (`unknown_hint` is appended to that message, e.g. the known
// names).
int Parse(const std::string& text, Graph* graph, const NameResolver& resolve,
          const std::string& unknown_hint = "");

// The names an expression text refers to (identifiers that are not function calls), for checks.
std::vector<std::string> NamesIn(const std::string& text);

// A hash of the graph's nodes (their operations, operands, constants and inputs): two graphs with
// the same fingerprint and size evaluate the same way node by node.
std::uint64_t Fingerprint(const Graph& graph);

// A C++ function template `template <typename T> void NAME(const T* in, T* v)` that computes
// the nodes `outputs` need in the order Program(graph, outputs).Run does, with the same
// operations, and writes each output node's value into v[node id]: for every output, v then
// holds what Program::Run leaves there. It uses std::sin etc. and ops:: (this header).
std::string EmitProgramCpp(const Graph& graph, const std::vector<int>& outputs,
                           const std::string& name);
// The statements of that function's body: one `const T t<id> = ...;` per node the outputs need,
// reading the inputs from `in` (a caller defines T, in and the usings EmitProgramCpp writes).
std::string EmitProgramStatements(const Graph& graph, const std::vector<int>& outputs);

// The nodes that `outputs` need, in dependency order, as instructions over a buffer of
// graph.size() scalars.
class Program {
 public:
  Program() = default;
  Program(const Graph& graph, const std::vector<int>& outputs);

  int buffer_size() const { return buffer_size_; }
  bool empty() const { return code_.empty(); }

  // Evaluates every instruction; values[id] is then node id's value for every node needed.
  template <typename T>
  void Run(const T* inputs, T* values) const;

 private:
  struct Instruction {
    Op op;
    int out, a, b, c;
    double value;  // constant, or a constant exponent of kPow (with b = -1)
  };
  std::vector<Instruction> code_;
  int buffer_size_ = 0;
};

// The operations of Program::Run that are not plain C++ operators, shared with the code that
// hybridgait-emit-cpp generates from a graph (generated_model.h), so that both compute the same
// values: comparisons and branches on the scalar's value (a Jet's derivative parts do not take
// part), the constant exponent 2 as a product.
namespace ops {
template <typename T>
T Min(const T& a, const T& b) { return ScalarValue(a) <= ScalarValue(b) ? a : b; }
template <typename T>
T Max(const T& a, const T& b) { return ScalarValue(a) >= ScalarValue(b) ? a : b; }
template <typename T>
T Less(const T& a, const T& b) { return T(ScalarValue(a) < ScalarValue(b) ? 1.0 : 0.0); }
template <typename T>
T LessEqual(const T& a, const T& b) { return T(ScalarValue(a) <= ScalarValue(b) ? 1.0 : 0.0); }
template <typename T>
T Greater(const T& a, const T& b) { return T(ScalarValue(a) > ScalarValue(b) ? 1.0 : 0.0); }
template <typename T>
T GreaterEqual(const T& a, const T& b) { return T(ScalarValue(a) >= ScalarValue(b) ? 1.0 : 0.0); }
template <typename T>
T Equal(const T& a, const T& b) { return T(ScalarValue(a) == ScalarValue(b) ? 1.0 : 0.0); }
template <typename T>
T NotEqual(const T& a, const T& b) { return T(ScalarValue(a) != ScalarValue(b) ? 1.0 : 0.0); }
template <typename T>
T Abs(const T& a) { return ScalarValue(a) < 0 ? -a : a; }
template <typename T>
T Sign(const T& a) {
  const double x = ScalarValue(a);
  return T(x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0));
}
template <typename T>
T If(const T& c, const T& a, const T& b) { return ScalarValue(c) != 0 ? a : b; }
template <typename T>
T PowConstant(const T& a, double e) {
  using std::pow;
  return e == 2 ? a * a : pow(a, e);
}
}  // namespace ops

template <typename T>
void Program::Run(const T* inputs, T* v) const {
  using std::atan2;
  using std::cos;
  using std::exp;
  using std::log;
  using std::pow;
  using std::sin;
  using std::sqrt;
  using std::tan;
  for (const Instruction& in : code_) {
    T& r = v[in.out];
    switch (in.op) {
      case Op::kConstant: r = T(in.value); break;
      case Op::kInput: r = inputs[in.a]; break;
      case Op::kAdd: r = v[in.a] + v[in.b]; break;
      case Op::kSub: r = v[in.a] - v[in.b]; break;
      case Op::kMul: r = v[in.a] * v[in.b]; break;
      case Op::kDiv: r = v[in.a] / v[in.b]; break;
      case Op::kPow: r = in.b < 0 ? ops::PowConstant(v[in.a], in.value) : pow(v[in.a], v[in.b]); break;
      case Op::kAtan2: r = atan2(v[in.a], v[in.b]); break;
      case Op::kMin: r = ops::Min(v[in.a], v[in.b]); break;
      case Op::kMax: r = ops::Max(v[in.a], v[in.b]); break;
      case Op::kLess: r = ops::Less(v[in.a], v[in.b]); break;
      case Op::kLessEqual: r = ops::LessEqual(v[in.a], v[in.b]); break;
      case Op::kGreater: r = ops::Greater(v[in.a], v[in.b]); break;
      case Op::kGreaterEqual: r = ops::GreaterEqual(v[in.a], v[in.b]); break;
      case Op::kEqual: r = ops::Equal(v[in.a], v[in.b]); break;
      case Op::kNotEqual: r = ops::NotEqual(v[in.a], v[in.b]); break;
      case Op::kNeg: r = -v[in.a]; break;
      case Op::kSin: r = sin(v[in.a]); break;
      case Op::kCos: r = cos(v[in.a]); break;
      case Op::kTan: r = tan(v[in.a]); break;
      case Op::kExp: r = exp(v[in.a]); break;
      case Op::kLog: r = log(v[in.a]); break;
      case Op::kSqrt: r = sqrt(v[in.a]); break;
      case Op::kAbs: r = ops::Abs(v[in.a]); break;
      case Op::kSign: r = ops::Sign(v[in.a]); break;
      case Op::kIf: r = ops::If(v[in.a], v[in.b], v[in.c]); break;
    }
  }
}

}  // namespace hybridgait::modelfile
