// algebra/child_process: a long call in a forked child, its answer, its failures, its reports,
// and a stop request that kills it at once.
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include "algebra/child_process.hpp"
#include "algebra/stop.hpp"

using namespace cuspidal;

TEST_CASE("child process: the answer, the reports in order, a failure's message", "[algebra][child]") {
  std::vector<std::string> seen;
  const std::string big(300000, 'x');  // larger than a pipe's buffer
  const std::string out = run_in_child(
      [&](const ChildReport& report) {
        for (int k = 0; k < 50; ++k) report("step " + std::to_string(k));
        return big + "end";
      },
      [&](const std::string& r) { seen.push_back(r); });
  CHECK(out == big + "end");
  REQUIRE(seen.size() == 50);
  CHECK(seen.front() == "step 0");
  CHECK(seen.back() == "step 49");
  CHECK_THROWS_WITH(run_in_child([](const ChildReport&) -> std::string { throw std::runtime_error("no luck"); }),
                    "no luck");
  CHECK(run_in_child([](const ChildReport&) { return std::string(); }).empty());
}

TEST_CASE("child process: a stop request kills a call that never polls, within a fraction of a second",
          "[algebra][child]") {
  std::atomic<bool> flag{false};
  const StopToken token(&flag, 0);
  StopScope scope(&token);
  std::thread ask([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    flag = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  bool stopped = false;
  try {
    run_in_child([](const ChildReport&) {
      for (volatile unsigned long k = 0;; ++k) {
      }
      return std::string();
    });
  } catch (const Stopped& s) {
    stopped = s.why == StopToken::Why::Signal;
  }
  ask.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(stopped);
  CHECK(s < 1.5);
  // A time limit the same way.
  const StopToken soon(nullptr, 0.2);
  StopScope inner(&soon);
  CHECK_THROWS_AS(run_in_child([](const ChildReport&) {
                    for (volatile unsigned long k = 0;; ++k) {
                    }
                    return std::string();
                  }),
                  Stopped);
}

#include "roots/real_roots.hpp"

TEST_CASE("child process: the positive real roots survive their text form exactly, rational roots found exact in a "
          "reducible factor", "[algebra][child]") {
  // (x - 15)(x - 25), (x^2 - 2)(3x^3 - 7x + 1) and 7x - 3: a rational root of a degree-2 factor and
  // of a linear one, irrational ones beside them.
  ZPoly a, b, c;
  a.set_coeff(0, 375), a.set_coeff(1, -40), a.set_coeff(2, 1);
  ZPoly b1, b2;
  b1.set_coeff(0, -2), b1.set_coeff(2, 1);
  b2.set_coeff(0, 1), b2.set_coeff(1, -7), b2.set_coeff(3, 3);
  b = b1 * b2;
  c.set_coeff(0, -3), c.set_coeff(1, 7);
  const PositiveRoots r = positive_real_roots({a, b, c}, 12, 1);
  int exact = 0;
  for (const auto& x : r.roots)
    if (x.lo == x.hi) {
      ++exact;
      CHECK(x.degree == 1);
    }
  CHECK(exact == 3);  // 15, 25 and 3/7
  const PositiveRoots back = deserialize_positive_roots(serialize(r));
  REQUIRE(back.roots.size() == r.roots.size());
  REQUIRE(back.basis.size() == r.basis.size());
  for (size_t k = 0; k < r.basis.size(); ++k) {
    CHECK(fmpz_poly_equal(back.basis[k].get(), r.basis[k].get()));
    CHECK(back.basis_of[k] == r.basis_of[k]);
  }
  for (size_t k = 0; k < r.roots.size(); ++k) {
    CHECK(back.roots[k].lo == r.roots[k].lo);
    CHECK(back.roots[k].hi == r.roots[k].hi);
    CHECK(back.roots[k].of == r.roots[k].of);
    CHECK(back.roots[k].degree == r.roots[k].degree);
    CHECK(back.roots[k].basis == r.roots[k].basis);
    CHECK(arb_equal(back.roots[k].ball.get(), r.roots[k].ball.get()));
  }
  CHECK(back.max_prec == r.max_prec);
}
