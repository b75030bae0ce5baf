// The expression language: parsing (precedence, errors with columns), the graph's sharing of
// equal subexpressions, symbolic derivatives against central differences and against ceres::Jet
// evaluation of the same graph, and allocation-free evaluation.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "hybridgait/modelfile/expression.h"

namespace hybridgait::modelfile {
namespace {

// Inputs x (0), y (1), a (2).
class Expressions : public ::testing::Test {
 protected:
  int P(const std::string& text) {
    return Parse(text, &g_, [this](const std::string& n) -> int {
      if (n == "x") return g_.Input(0);
      if (n == "y") return g_.Input(1);
      if (n == "a") return g_.Input(2);
      return -1;
    });
  }
  double Eval(int node, double x, double y, double a = 0.7) {
    const Program prog(g_, {node});
    const double in[3] = {x, y, a};
    std::vector<double> v(static_cast<size_t>(prog.buffer_size()));
    prog.Run(in, v.data());
    return v[static_cast<size_t>(node)];
  }
  double Value(const std::string& text, double x, double y, double a = 0.7) {
    return Eval(P(text), x, y, a);
  }
  Graph g_;
};

TEST_F(Expressions, PrecedenceAndFunctions) {
  const double x = 0.3, y = -1.2, a = 0.7;
  EXPECT_DOUBLE_EQ(Value("1 + 2*3", x, y), 7);
  EXPECT_DOUBLE_EQ(Value("2^3^2", x, y), 512);         // right-associative
  EXPECT_DOUBLE_EQ(Value("-x^2", x, y), -(x * x));      // unary minus binds looser than ^
  EXPECT_DOUBLE_EQ(Value("(1 + 2)*3", x, y), 9);
  EXPECT_DOUBLE_EQ(Value("8/2/2", x, y), 2);            // left-associative
  EXPECT_DOUBLE_EQ(Value("1e-3*x + 2.5E2", x, y), 1e-3 * x + 250);
  EXPECT_DOUBLE_EQ(Value("a*sin(x) + cos(y)*tan(x)", x, y), a * std::sin(x) + std::cos(y) * std::tan(x));
  EXPECT_DOUBLE_EQ(Value("exp(x) + log(a) + sqrt(a)", x, y), std::exp(x) + std::log(a) + std::sqrt(a));
  EXPECT_DOUBLE_EQ(Value("atan2(y, x)", x, y), std::atan2(y, x));
  EXPECT_DOUBLE_EQ(Value("abs(y) + min(x, y) + max(x, y)", x, y), std::fabs(y) + y + x);
  EXPECT_DOUBLE_EQ(Value("if(x < y, 1, 2) + if(x >= y, 10, 20)", x, y), 2 + 10);
  EXPECT_DOUBLE_EQ(Value("(x <= 0.3) + (x > 0.3) + (y == -1.2) + (y != -1.2)", x, y), 2);
  EXPECT_DOUBLE_EQ(Value("pi", x, y), M_PI);
}

TEST_F(Expressions, EqualSubexpressionsAreOneNode) {
  const int a = P("sin(x)*a + y");
  const int size = g_.size();
  EXPECT_EQ(P("y + a * sin( x )"), a);  // same text modulo order of a commutative operation
  EXPECT_EQ(g_.size(), size);
  const int b = P("sin(x)*sin(x)");
  EXPECT_EQ(g_.node(b).a, g_.node(b).b);  // one sin node
  EXPECT_TRUE(g_.IsConstant(P("2*3 - 6"), 0));  // folded
  EXPECT_EQ(P("x*1 + 0"), g_.Input(0));        // simplified
}

TEST_F(Expressions, DerivativesMatchCentralDifferences) {
  const std::vector<std::string> texts = {
      "a*sin(x)*cos(y) + x^3/y",      "exp(x*y) - log(a + x^2)", "sqrt(1 + x^2 + y^2)",
      "atan2(y - x, a + x)",          "tan(x) * abs(y)",         "x^y",  // y variable: x^y (log x)
      "min(x, y) + max(x*x, y)",      "if(x > y, x*x, y^2) - (x/y)^2.5",
  };
  const double x0 = 0.7, y0 = 1.3;
  for (const std::string& t : texts) {
    const int f = P(t);
    for (int k = 0; k < 2; ++k) {
      const int d = g_.Derivative(f, k);
      const double h = 1e-6;
      const double fp = k == 0 ? Value(t, x0 + h, y0) : Value(t, x0, y0 + h);
      const double fm = k == 0 ? Value(t, x0 - h, y0) : Value(t, x0, y0 - h);
      const double fd = (fp - fm) / (2 * h);
      EXPECT_NEAR(Eval(d, x0, y0), fd, 1e-7 * (1 + std::fabs(fd))) << t << " d/d" << (k ? "y" : "x");
    }
  }
}

TEST_F(Expressions, SecondDerivativesAgreeWithJetOfFirst) {
  // d2f/dx dy from the graph against the Jet derivative of the graph's df/dx.
  const int f = P("a*sin(x)*cos(y)^2 + x^3*y/(1 + y^2) + sqrt(x*x + y*y)");
  const int fx = g_.Derivative(f, 0);
  const int fxy = g_.Derivative(fx, 1);
  using J = ceres::Jet<double, 2>;
  const Program prog(g_, {fx});
  const J in[3] = {J(0.4, 0), J(-0.8, 1), J(0.7)};
  std::vector<J> v(static_cast<size_t>(prog.buffer_size()));
  prog.Run(in, v.data());
  EXPECT_NEAR(v[static_cast<size_t>(fx)].a, Eval(fx, 0.4, -0.8), 1e-14);
  EXPECT_NEAR(v[static_cast<size_t>(fx)].v[1], Eval(fxy, 0.4, -0.8), 1e-13);
  EXPECT_NEAR(v[static_cast<size_t>(fx)].v[0], Eval(g_.Derivative(fx, 0), 0.4, -0.8), 1e-13);
}

TEST_F(Expressions, ErrorsCarryTheColumn) {
  const auto column = [this](const std::string& text) {
    try {
      P(text);
    } catch (const ExpressionError& e) {
      return e.column();
    }
    return -1;
  };
  EXPECT_EQ(column("x + thta*2"), 5);     // unknown name
  EXPECT_EQ(column("sinn(x)"), 1);        // unknown function
  EXPECT_EQ(column("(x + y"), 7);         // missing ')'
  EXPECT_EQ(column("x y"), 3);            // two terms without an operator
  EXPECT_EQ(column("atan2(x)"), 8);       // wrong number of arguments
  EXPECT_EQ(column("x < y < a"), 7);      // chained comparison
  EXPECT_EQ(column(""), 1);               // empty
  EXPECT_EQ(column("x + * y"), 5);
  EXPECT_EQ(column("1.2.3"), 1);          // malformed number
  try {
    P("x + thta");
    FAIL();
  } catch (const ExpressionError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown name 'thta'"), std::string::npos) << e.what();
  }
}

TEST_F(Expressions, NamesInSkipsFunctionsAndExponents) {
  EXPECT_EQ(NamesIn("a*sin(x) + 1e-3*y - hip.x"),
            (std::vector<std::string>{"a", "x", "y", "hip.x"}));
}

TEST_F(Expressions, EmitsStraightLineCpp) {
  const int f = P("a*sin(x) + if(x > y, x^2, y)");
  const int d = g_.Derivative(f, 0);
  const std::string code = EmitProgramCpp(g_, {f, d, f}, "Run");
  // A function template of straight-line code: one definition per node, the outputs written into
  // v at their node ids (once each), the operations Program runs.
  EXPECT_EQ(code.find("template <typename T>\nvoid Run(const T* in, T* v) {"), 0u) << code;
  EXPECT_NE(code.find("= in[0];"), std::string::npos) << code;
  EXPECT_NE(code.find("sin(t"), std::string::npos) << code;
  EXPECT_NE(code.find("cos(t"), std::string::npos) << code;  // the derivative
  EXPECT_NE(code.find("ops::PowConstant(t"), std::string::npos) << code;
  EXPECT_NE(code.find("ops::If(t"), std::string::npos) << code;
  const std::string out_f = "v[" + std::to_string(f) + "] = t" + std::to_string(f) + ";";
  EXPECT_NE(code.find(out_f), std::string::npos) << code;
  EXPECT_EQ(code.find(out_f), code.rfind(out_f)) << code;
  EXPECT_NE(code.find("v[" + std::to_string(d) + "] = "), std::string::npos) << code;
  EXPECT_EQ(code.find("for"), std::string::npos);
}

TEST_F(Expressions, FingerprintTellsGraphsApart) {
  Graph other = g_;
  EXPECT_EQ(Fingerprint(other), Fingerprint(g_));
  P("a*sin(x)");
  EXPECT_NE(Fingerprint(other), Fingerprint(g_));  // new nodes
  Graph a, b;
  a.Add(a.Input(0), a.Constant(1.5));
  b.Add(b.Input(0), b.Constant(2.5));
  EXPECT_NE(Fingerprint(a), Fingerprint(b));  // same shape, another constant
}

TEST_F(Expressions, EvaluationAllocatesNothing) {
  if (!testing::AllocationCounter::Available()) GTEST_SKIP() << "allocation counting unavailable";
  const int f = P("a*sin(x)*cos(y) + sqrt(x*x + y*y) + if(x < y, x, y)");
  const int d = g_.Derivative(f, 0);
  const Program prog(g_, {f, d});
  std::vector<double> v(static_cast<size_t>(prog.buffer_size()));
  using J = ceres::Jet<double, 3>;
  std::vector<J> vj(static_cast<size_t>(prog.buffer_size()));
  const double in[3] = {0.1, 0.2, 0.3};
  const J inj[3] = {J(0.1, 0), J(0.2, 1), J(0.3, 2)};
  testing::AllocationCounter counter;
  prog.Run(in, v.data());
  prog.Run(inj, vj.data());
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace hybridgait::modelfile
