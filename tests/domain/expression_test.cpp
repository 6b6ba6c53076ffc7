// Text expressions: values, errors, and evaluation from several threads.
#include "tessa/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "tessa/error.hpp"

namespace tessa {
namespace {

TEST(Expression, Values) {
  const ImplicitFunction f = parse_expression("x^2 + y^2 + z^2 - 1");
  EXPECT_DOUBLE_EQ(f({0, 0, 0}), -1.0);
  EXPECT_DOUBLE_EQ(f({1, 2, 3}), 13.0);
  EXPECT_DOUBLE_EQ(f({0.5, -0.5, 0.25}), 0.5625 - 1.0);
  const ImplicitFunction g = parse_expression("sqrt(x*x + y*y) - 2*sin(pi/2) + abs(z) + _pi*0");
  EXPECT_DOUBLE_EQ(g({3, 4, -1}), 4.0);
  const ImplicitFunction h = parse_expression("min(x, y) - max(z, 1)");
  EXPECT_DOUBLE_EQ(h({2, 3, 5}), -3.0);
  // NaN is a value, not a parse error; the domain reports it where it occurs.
  const ImplicitFunction n = parse_expression("sqrt(x - 1)");
  EXPECT_TRUE(std::isnan(n({0, 0, 0})));
  EXPECT_DOUBLE_EQ(n({5, 0, 0}), 2.0);
}

TEST(Expression, CopiesShareTheExpression) {
  ImplicitFunction f = parse_expression("x + 2*y + 3*z");
  const ImplicitFunction copy = f;
  f = nullptr;
  EXPECT_DOUBLE_EQ(copy({1, 1, 1}), 6.0);
}

TEST(Expression, Errors) {
  const auto message = [](const std::string& text) -> std::string {
    try {
      parse_expression(text);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no InputError)";
  };
  std::string m = message("x^2+");
  EXPECT_EQ(m.rfind("bad expression 'x^2+': ", 0), 0u) << m;
  EXPECT_GT(m.size(), std::string("bad expression 'x^2+': ").size());
  m = message("x + w");
  EXPECT_EQ(m.rfind("bad expression 'x + w': ", 0), 0u) << m;
  EXPECT_NE(m.find('w', 20), std::string::npos) << m;
  EXPECT_THROW(parse_expression(""), InputError);
  EXPECT_THROW(parse_expression("sin(x"), InputError);
  EXPECT_THROW(parse_expression("x, y"), InputError);
  EXPECT_THROW(parse_expression("foo(x)"), InputError);
}

TEST(Expression, ThreadsEvaluateIndependently) {
  const ImplicitFunction f = parse_expression("x*x - y + 3*z");
  const ImplicitFunction g = parse_expression("x - y*y");
  constexpr int kThreads = 4, kSteps = 20000;
  std::vector<int> wrong(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int s = 0; s < kSteps; ++s) {
        const double x = t + s * 1e-3, y = -s * 2e-3, z = t * 0.5;
        if (f({x, y, z}) != x * x - y + 3 * z) ++wrong[t];
        if (g({y, x, z}) != y - x * x) ++wrong[t];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
}

TEST(Expression, DomainQueriesFromSeveralThreads) {
  auto domain = make_implicit_domain(parse_expression("x^2 + y^2 + z^2 - 1"), {{0, 0, 0}, 2.0});
  constexpr int kThreads = 4;
  std::vector<int> wrong(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int s = 0; s < 500; ++s) {
        const double angle = 0.01 * s + t;
        const Vec3 out{1.8 * std::cos(angle), 1.8 * std::sin(angle), 0.1 * t};
        const auto hit = domain->intersect({0, 0, 0}, out);
        if (!hit || std::abs(norm(hit->point) - 1.0) > domain->error_bound()) ++wrong[t];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
}

TEST(Expression, ManyExpressionsInOneThread) {
  // More live expressions than any small cache, evaluated in turn.
  std::vector<ImplicitFunction> fs;
  for (int i = 0; i < 40; ++i) fs.push_back(parse_expression("x + " + std::to_string(i)));
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 40; ++i) EXPECT_DOUBLE_EQ(fs[i]({1, 0, 0}), 1.0 + i);
  }
}

}  // namespace
}  // namespace tessa
