#include "hybridgait/modelfile/expression.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>

namespace hybridgait::modelfile {

namespace {

std::uint64_t Bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

double Fold(Op op, double a, double b, double c) {
  switch (op) {
    case Op::kAdd: return a + b;
    case Op::kSub: return a - b;
    case Op::kMul: return a * b;
    case Op::kDiv: return a / b;
    case Op::kPow: return b == 2 ? a * a : std::pow(a, b);
    case Op::kAtan2: return std::atan2(a, b);
    case Op::kMin: return a <= b ? a : b;
    case Op::kMax: return a >= b ? a : b;
    case Op::kLess: return a < b ? 1 : 0;
    case Op::kLessEqual: return a <= b ? 1 : 0;
    case Op::kGreater: return a > b ? 1 : 0;
    case Op::kGreaterEqual: return a >= b ? 1 : 0;
    case Op::kEqual: return a == b ? 1 : 0;
    case Op::kNotEqual: return a != b ? 1 : 0;
    case Op::kNeg: return -a;
    case Op::kSin: return std::sin(a);
    case Op::kCos: return std::cos(a);
    case Op::kTan: return std::tan(a);
    case Op::kExp: return std::exp(a);
    case Op::kLog: return std::log(a);
    case Op::kSqrt: return std::sqrt(a);
    case Op::kAbs: return std::fabs(a);
    case Op::kSign: return a > 0 ? 1 : (a < 0 ? -1 : 0);
    case Op::kIf: return a != 0 ? b : c;
    default: return 0;
  }
}

}  // namespace

int Graph::Intern(const Node& n) {
  const auto key = std::make_tuple(static_cast<int>(n.op), n.a, n.b, n.c, Bits(n.value), n.index);
  const auto it = interned_.find(key);
  if (it != interned_.end()) return it->second;
  nodes_.push_back(n);
  const int id = size() - 1;
  interned_.emplace(key, id);
  return id;
}

int Graph::Constant(double value) {
  Node n;
  n.op = Op::kConstant;
  n.value = value == 0 ? 0.0 : value;  // one zero node, not +0 and -0
  return Intern(n);
}

int Graph::Input(int index) {
  Node n;
  n.op = Op::kInput;
  n.index = index;
  return Intern(n);
}

bool Graph::IsConstant(int id, double value) const {
  return node(id).op == Op::kConstant && node(id).value == value;
}

int Graph::Make(Op op, int a, int b, int c) {
  const auto is_const = [&](int id) { return id >= 0 && node(id).op == Op::kConstant; };
  // Constant folding.
  const bool all_const = is_const(a) && (b < 0 || is_const(b)) && (c < 0 || is_const(c));
  if (all_const) {
    return Constant(Fold(op, node(a).value, b >= 0 ? node(b).value : 0,
                         c >= 0 ? node(c).value : 0));
  }
  switch (op) {
    case Op::kAdd:
      if (IsConstant(a, 0)) return b;
      if (IsConstant(b, 0)) return a;
      if (node(b).op == Op::kNeg) return Make(Op::kSub, a, node(b).a);
      if (b < a) std::swap(a, b);  // commutative: one node for a + b and b + a
      break;
    case Op::kSub:
      if (IsConstant(b, 0)) return a;
      if (IsConstant(a, 0)) return Make(Op::kNeg, b);
      if (a == b) return Constant(0);
      if (node(b).op == Op::kNeg) return Make(Op::kAdd, a, node(b).a);
      break;
    case Op::kMul:
      if (IsConstant(a, 0) || IsConstant(b, 0)) return Constant(0);
      if (IsConstant(a, 1)) return b;
      if (IsConstant(b, 1)) return a;
      if (IsConstant(a, -1)) return Make(Op::kNeg, b);
      if (IsConstant(b, -1)) return Make(Op::kNeg, a);
      if (node(a).op == Op::kNeg && node(b).op == Op::kNeg) return Make(Op::kMul, node(a).a, node(b).a);
      if (node(a).op == Op::kNeg) return Make(Op::kNeg, Make(Op::kMul, node(a).a, b));
      if (node(b).op == Op::kNeg) return Make(Op::kNeg, Make(Op::kMul, a, node(b).a));
      if (b < a) std::swap(a, b);
      break;
    case Op::kDiv:
      if (IsConstant(a, 0)) return Constant(0);
      if (IsConstant(b, 1)) return a;
      if (node(a).op == Op::kNeg) return Make(Op::kNeg, Make(Op::kDiv, node(a).a, b));
      break;
    case Op::kPow:
      if (IsConstant(b, 1)) return a;
      if (IsConstant(b, 0)) return Constant(1);
      break;
    case Op::kNeg:
      if (node(a).op == Op::kNeg) return node(a).a;
      break;
    case Op::kIf:
      if (is_const(a)) return node(a).value != 0 ? b : c;
      if (b == c) return b;
      break;
    default:
      break;
  }
  Node n;
  n.op = op;
  n.a = a;
  n.b = b;
  n.c = c;
  return Intern(n);
}

bool Graph::DependsOn(int id, int index) const {
  std::vector<char> seen(static_cast<size_t>(id + 1), 0);
  std::vector<int> stack = {id};
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    if (k < 0 || seen[static_cast<size_t>(k)]) continue;
    seen[static_cast<size_t>(k)] = 1;
    const Node& n = node(k);
    if (n.op == Op::kInput && n.index == index) return true;
    stack.push_back(n.a);
    stack.push_back(n.b);
    stack.push_back(n.c);
  }
  return false;
}

int Graph::Derivative(int id, int index) {
  const auto memo = derivatives_.find({id, index});
  if (memo != derivatives_.end()) return memo->second;
  const Node n = node(id);  // a copy: nodes_ grows below
  int d = -1;
  const auto da = [&] { return Derivative(n.a, index); };
  const auto db = [&] { return Derivative(n.b, index); };
  switch (n.op) {
    case Op::kConstant: d = Constant(0); break;
    case Op::kInput: d = Constant(n.index == index ? 1 : 0); break;
    case Op::kAdd: d = Add(da(), db()); break;
    case Op::kSub: d = Sub(da(), db()); break;
    case Op::kMul: d = Add(Mul(da(), n.b), Mul(n.a, db())); break;
    case Op::kDiv: d = Div(Sub(da(), Mul(id, db())), n.b); break;
    case Op::kPow:
      if (node(n.b).op == Op::kConstant) {
        const double e = node(n.b).value;
        d = Mul(Mul(Constant(e), Make(Op::kPow, n.a, Constant(e - 1))), da());
      } else {
        d = Mul(id, Add(Mul(db(), Make(Op::kLog, n.a)), Div(Mul(n.b, da()), n.a)));
      }
      break;
    case Op::kAtan2:  // atan2(y, x): (x dy - y dx) / (x^2 + y^2)
      d = Div(Sub(Mul(n.b, da()), Mul(n.a, db())), Add(Mul(n.a, n.a), Mul(n.b, n.b)));
      break;
    case Op::kMin: d = Make(Op::kIf, Make(Op::kLessEqual, n.a, n.b), da(), db()); break;
    case Op::kMax: d = Make(Op::kIf, Make(Op::kGreaterEqual, n.a, n.b), da(), db()); break;
    case Op::kNeg: d = Neg(da()); break;
    case Op::kSin: d = Mul(Make(Op::kCos, n.a), da()); break;
    case Op::kCos: d = Neg(Mul(Make(Op::kSin, n.a), da())); break;
    case Op::kTan: d = Mul(Add(Constant(1), Mul(id, id)), da()); break;
    case Op::kExp: d = Mul(id, da()); break;
    case Op::kLog: d = Div(da(), n.a); break;
    case Op::kSqrt: d = Div(da(), Mul(Constant(2), id)); break;
    case Op::kAbs: d = Mul(Make(Op::kSign, n.a), da()); break;
    case Op::kIf: d = Make(Op::kIf, n.a, db(), Derivative(n.c, index)); break;
    default:  // comparisons, sign: piecewise constant
      d = Constant(0);
      break;
  }
  derivatives_[{id, index}] = d;
  return d;
}

// ---- Parser ----

namespace {

struct Function {
  const char* name;
  Op op;
  int arity;
};
constexpr Function kFunctions[] = {
    {"sin", Op::kSin, 1},     {"cos", Op::kCos, 1},   {"tan", Op::kTan, 1},
    {"exp", Op::kExp, 1},     {"log", Op::kLog, 1},   {"sqrt", Op::kSqrt, 1},
    {"abs", Op::kAbs, 1},     {"atan2", Op::kAtan2, 2}, {"min", Op::kMin, 2},
    {"max", Op::kMax, 2},     {"if", Op::kIf, 3},
};

bool IdentStart(char ch) { return std::isalpha(static_cast<unsigned char>(ch)) || ch == '_'; }
bool IdentChar(char ch) {
  return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.';
}

class Parser {
 public:
  Parser(const std::string& text, Graph* g, const NameResolver* resolve, std::string hint)
      : s_(text), g_(g), resolve_(resolve), hint_(std::move(hint)) {}

  int ParseAll() {
    Skip();
    if (pos_ >= s_.size()) Fail("empty expression; write a number or a formula such as \"a*sin(q)\"");
    const int r = Comparison();
    Skip();
    if (pos_ < s_.size()) {
      Fail(std::string("unexpected '") + s_[pos_] + "' after a complete expression; " +
           "join terms with an operator (+ - * / ^)");
    }
    return r;
  }

  // Names only (no graph), for NamesIn.
  std::vector<std::string> Names() {
    std::vector<std::string> out;
    size_t i = 0;
    while (i < s_.size()) {
      if (IdentStart(s_[i]) && (i == 0 || !IdentChar(s_[i - 1]))) {
        size_t j = i;
        while (j < s_.size() && IdentChar(s_[j])) ++j;
        size_t k = j;
        while (k < s_.size() && std::isspace(static_cast<unsigned char>(s_[k]))) ++k;
        if (k >= s_.size() || s_[k] != '(') out.push_back(s_.substr(i, j - i));
        i = j;
      } else if (std::isdigit(static_cast<unsigned char>(s_[i]))) {
        // skip a number with its exponent (1e-3 is not the name e)
        while (i < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i])) || s_[i] == '.' ||
                                 ((s_[i] == '-' || s_[i] == '+') && (s_[i - 1] == 'e' || s_[i - 1] == 'E')))) {
          ++i;
        }
      } else {
        ++i;
      }
    }
    return out;
  }

 private:
  [[noreturn]] void Fail(const std::string& what, size_t at) const {
    throw ExpressionError(what, static_cast<int>(at) + 1);
  }
  [[noreturn]] void Fail(const std::string& what) const { Fail(what, pos_); }

  void Skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool Accept(const char* tok) {
    Skip();
    const size_t n = std::strlen(tok);
    if (s_.compare(pos_, n, tok) == 0) {
      pos_ += n;
      return true;
    }
    return false;
  }

  int Comparison() {
    const int a = Additive();
    Skip();
    static const std::pair<const char*, Op> kComparisons[] = {
        {"<=", Op::kLessEqual}, {">=", Op::kGreaterEqual}, {"==", Op::kEqual},
        {"!=", Op::kNotEqual},  {"<", Op::kLess},          {">", Op::kGreater}};
    for (const auto& [tok, op] : kComparisons) {
      if (Accept(tok)) {
        const int b = Additive();
        Skip();
        if (pos_ < s_.size() && (s_[pos_] == '<' || s_[pos_] == '>' || s_[pos_] == '=')) {
          Fail("comparisons do not chain (a < b < c); use min/max or if()");
        }
        return g_->Make(op, a, b);
      }
    }
    return a;
  }
  int Additive() {
    int r = Term();
    for (;;) {
      if (Accept("+")) {
        r = g_->Add(r, Term());
      } else if (Accept("-")) {
        r = g_->Sub(r, Term());
      } else {
        return r;
      }
    }
  }
  int Term() {
    int r = Unary();
    for (;;) {
      if (Accept("*")) {
        r = g_->Mul(r, Unary());
      } else if (Accept("/")) {
        r = g_->Div(r, Unary());
      } else {
        return r;
      }
    }
  }
  int Unary() {
    // Nesting (parentheses, unary signs, exponents) is bounded so that no text can exhaust the
    // stack of this recursive parser.
    if (++depth_ > kMaxDepth) Fail("the expression nests too deeply (more than 200 levels); simplify it");
    int r;
    if (Accept("-")) {
      r = g_->Neg(Unary());
    } else if (Accept("+")) {
      r = Unary();
    } else {
      r = Power();
    }
    --depth_;
    return r;
  }
  int Power() {
    const int base = Primary();
    if (Accept("^")) return g_->Make(Op::kPow, base, Unary());  // right-associative; -x^2 = -(x^2)
    return base;
  }
  int Primary() {
    Skip();
    if (pos_ >= s_.size()) Fail("the expression ends where a number, name or '(' is expected");
    const char ch = s_[pos_];
    if (std::isdigit(static_cast<unsigned char>(ch)) || ch == '.') return Number();
    if (IdentStart(ch)) return NameOrCall();
    if (Accept("(")) {
      const int r = Comparison();
      if (!Accept(")")) Fail("missing ')'; close the parenthesis");
      return r;
    }
    Fail(std::string("unexpected '") + ch + "' where a number, name or '(' is expected");
  }
  int Number() {
    const size_t start = pos_;
    while (pos_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '.')) ++pos_;
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      size_t k = pos_ + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      if (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) {
        pos_ = k;
        while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      }
    }
    const std::string text = s_.substr(start, pos_ - start);
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double v = 0;
    in >> v;
    if (in.fail() || !in.eof() || !std::isfinite(v)) {
      Fail("malformed number '" + text + "'; write e.g. 0.5 or 1e-3", start);
    }
    return g_->Constant(v);
  }
  int NameOrCall() {
    const size_t start = pos_;
    while (pos_ < s_.size() && IdentChar(s_[pos_])) ++pos_;
    const std::string name = s_.substr(start, pos_ - start);
    Skip();
    if (pos_ < s_.size() && s_[pos_] == '(') {
      const Function* f = nullptr;
      for (const Function& fn : kFunctions) {
        if (name == fn.name) f = &fn;
      }
      if (f == nullptr) {
        Fail("unknown function '" + name +
                 "'; known: sin, cos, tan, exp, log, sqrt, atan2, abs, min, max, if",
             start);
      }
      ++pos_;
      int args[3] = {-1, -1, -1};
      for (int i = 0; i < f->arity; ++i) {
        if (i > 0 && !Accept(",")) {
          Fail(std::string(f->name) + "() takes " + std::to_string(f->arity) +
               " arguments; separate them with ','");
        }
        args[i] = Comparison();
      }
      if (!Accept(")")) {
        Fail(std::string(f->name) + "() takes " + std::to_string(f->arity) +
             " argument" + (f->arity > 1 ? "s" : "") + "; close it with ')'");
      }
      return g_->Make(f->op, args[0], args[1], args[2]);
    }
    if (name == "pi") return g_->Constant(M_PI);
    const int id = (*resolve_)(name);
    if (id < 0) Fail("unknown name '" + name + "'" + hint_, start);
    return id;
  }

  static constexpr int kMaxDepth = 200;
  const std::string& s_;
  size_t pos_ = 0;
  int depth_ = 0;
  Graph* g_;
  const NameResolver* resolve_;
  std::string hint_;
};

}  // namespace

int Parse(const std::string& text, Graph* graph, const NameResolver& resolve,
          const std::string& unknown_hint) {
  Parser p(text, graph, &resolve, unknown_hint);
  return p.ParseAll();
}

std::vector<std::string> NamesIn(const std::string& text) {
  Parser p(text, nullptr, nullptr, "");
  return p.Names();
}

// ---- Program ----

namespace {

// need[id] != 0 for every node that `outputs` depend on.
std::vector<char> NeededNodes(const Graph& g, const std::vector<int>& outputs) {
  std::vector<char> need(static_cast<size_t>(g.size()), 0);
  for (int o : outputs) {
    if (o >= 0) need[static_cast<size_t>(o)] = 1;
  }
  // Node operands have smaller ids: one backward sweep marks everything needed.
  for (int id = g.size() - 1; id >= 0; --id) {
    if (!need[static_cast<size_t>(id)]) continue;
    const Node& n = g.node(id);
    for (int k : {n.a, n.b, n.c}) {
      if (k >= 0) need[static_cast<size_t>(k)] = 1;
    }
  }
  return need;
}

}  // namespace

Program::Program(const Graph& g, const std::vector<int>& outputs) {
  const std::vector<char> need = NeededNodes(g, outputs);
  for (int id = 0; id < g.size(); ++id) {
    if (!need[static_cast<size_t>(id)]) continue;
    const Node& n = g.node(id);
    Instruction in{n.op, id, n.a, n.b, n.c, n.value};
    if (n.op == Op::kInput) in.a = n.index;
    if (n.op == Op::kPow && g.node(n.b).op == Op::kConstant) {
      in.b = -1;
      in.value = g.node(n.b).value;
    }
    code_.push_back(in);
  }
  buffer_size_ = g.size();
}

std::uint64_t Fingerprint(const Graph& g) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over every node's fields
  const auto mix = [&h](std::uint64_t x) {
    for (int k = 0; k < 8; ++k) {
      h ^= (x >> (8 * k)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (int id = 0; id < g.size(); ++id) {
    const Node& n = g.node(id);
    mix(static_cast<std::uint64_t>(n.op));
    for (int k : {n.a, n.b, n.c, n.index}) mix(static_cast<std::uint64_t>(static_cast<std::int64_t>(k)));
    mix(Bits(n.value));
  }
  return h;
}

// ---- C++ emission ----

namespace {

// A double as an exact C++ literal (hexadecimal floating point; infinities and NaN by name).
std::string Literal(double x) {
  if (std::isnan(x)) return "std::numeric_limits<double>::quiet_NaN()";
  if (std::isinf(x)) return x > 0 ? "std::numeric_limits<double>::infinity()" : "-std::numeric_limits<double>::infinity()";
  std::ostringstream os;
  os << std::hexfloat << x;
  return os.str();
}

}  // namespace

std::string EmitProgramCpp(const Graph& g, const std::vector<int>& outputs, const std::string& name) {
  std::ostringstream os;
  os << "template <typename T>\nvoid " << name << "(const T* in, T* v) {\n"
     << "  using std::atan2; using std::cos; using std::exp; using std::log; using std::pow;\n"
     << "  using std::sin; using std::sqrt; using std::tan;\n"
     << "  namespace ops = hybridgait::modelfile::ops;\n"
     << "  (void)in;\n"
     << EmitProgramStatements(g, outputs);
  std::vector<char> written(static_cast<size_t>(g.size()), 0);
  for (int o : outputs) {
    if (o < 0 || written[static_cast<size_t>(o)]) continue;
    written[static_cast<size_t>(o)] = 1;
    os << "  v[" << o << "] = t" << o << ";\n";
  }
  os << "  (void)v;\n}\n";
  return os.str();
}

std::string EmitProgramStatements(const Graph& g, const std::vector<int>& outputs) {
  std::ostringstream os;
  const std::vector<char> need = NeededNodes(g, outputs);
  const auto t = [](int id) { return "t" + std::to_string(id); };
  const auto call = [&](const char* f, const Node& n, int args) {
    std::string s = std::string(f) + "(" + t(n.a);
    if (args > 1) s += ", " + t(n.b);
    if (args > 2) s += ", " + t(n.c);
    return s + ")";
  };
  for (int id = 0; id < g.size(); ++id) {
    if (!need[static_cast<size_t>(id)]) continue;
    const Node& n = g.node(id);
    std::string e;
    switch (n.op) {
      case Op::kConstant: e = "T(" + Literal(n.value) + ")"; break;
      case Op::kInput: e = "in[" + std::to_string(n.index) + "]"; break;
      case Op::kAdd: e = t(n.a) + " + " + t(n.b); break;
      case Op::kSub: e = t(n.a) + " - " + t(n.b); break;
      case Op::kMul: e = t(n.a) + " * " + t(n.b); break;
      case Op::kDiv: e = t(n.a) + " / " + t(n.b); break;
      case Op::kPow:
        // As Program: a constant exponent is a double (2 a product), any other a scalar.
        e = g.node(n.b).op == Op::kConstant
                ? "ops::PowConstant(" + t(n.a) + ", " + Literal(g.node(n.b).value) + ")"
                : call("pow", n, 2);
        break;
      case Op::kAtan2: e = call("atan2", n, 2); break;
      case Op::kMin: e = call("ops::Min", n, 2); break;
      case Op::kMax: e = call("ops::Max", n, 2); break;
      case Op::kLess: e = call("ops::Less", n, 2); break;
      case Op::kLessEqual: e = call("ops::LessEqual", n, 2); break;
      case Op::kGreater: e = call("ops::Greater", n, 2); break;
      case Op::kGreaterEqual: e = call("ops::GreaterEqual", n, 2); break;
      case Op::kEqual: e = call("ops::Equal", n, 2); break;
      case Op::kNotEqual: e = call("ops::NotEqual", n, 2); break;
      case Op::kNeg: e = "-" + t(n.a); break;
      case Op::kSin: e = call("sin", n, 1); break;
      case Op::kCos: e = call("cos", n, 1); break;
      case Op::kTan: e = call("tan", n, 1); break;
      case Op::kExp: e = call("exp", n, 1); break;
      case Op::kLog: e = call("log", n, 1); break;
      case Op::kSqrt: e = call("sqrt", n, 1); break;
      case Op::kAbs: e = call("ops::Abs", n, 1); break;
      case Op::kSign: e = call("ops::Sign", n, 1); break;
      case Op::kIf: e = call("ops::If", n, 3); break;
    }
    // (A constant that is only a pow's exponent is written into that call as a literal.)
    os << (n.op == Op::kConstant ? "  [[maybe_unused]] const T " : "  const T ") << t(id) << " = " << e << ";\n";
  }
  return os.str();
}

}  // namespace hybridgait::modelfile
