#pragma once
// Catch2 matchers for the tests beside Catch's own (WithinAbs, WithinRel, Contains, ...).
//
//   CHECK_THAT(r.x, gyro::testing::IsApprox(model.exact(t, x0), 1e-10));
//
// passes when every coefficient of the Eigen dense object under test is within abs_tol of the expected
// one (max-abs norm of the difference <= abs_tol, shapes equal). On failure it prints both objects and
// the max-abs difference. Use one matcher per check: the difference shown is the one of its last match.

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace gyro::testing {

/// An Eigen dense object as one line: [a, b, c] for a vector, [a, b; c, d] for a matrix (row by row).
template <class Derived>
std::string format_dense(const Eigen::DenseBase<Derived>& m) {
  std::ostringstream os;
  os.precision(17);
  const bool column = m.cols() == 1;  // a column vector prints as a row
  os << '[';
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (i > 0 || j > 0) os << (j > 0 || column ? ", " : "; ");
      os << m(i, j);
    }
  os << ']';
  return os.str();
}

template <class Plain>
class IsApproxMatcher final : public Catch::MatcherBase<Plain> {
 public:
  using Real = typename Eigen::NumTraits<typename Plain::Scalar>::Real;
  IsApproxMatcher(Plain expected, Real abs_tol) : expected_(std::move(expected)), abs_tol_(abs_tol) {}

  bool match(const Plain& actual) const override {
    shape_ok_ = actual.rows() == expected_.rows() && actual.cols() == expected_.cols();
    if (!shape_ok_) return false;
    // by hand rather than maxCoeff(), which may skip a NaN: a NaN coefficient fails and is reported
    difference_ = 0;
    for (Eigen::Index j = 0; j < expected_.cols(); ++j)
      for (Eigen::Index i = 0; i < expected_.rows(); ++i) {
        using std::abs;
        const Real d = abs(actual(i, j) - expected_(i, j));
        if (std::isnan(d) || d > difference_) difference_ = d;
      }
    return difference_ <= abs_tol_;  // false for a NaN difference
  }
  std::string describe() const override {
    std::ostringstream os;
    os.precision(3);
    os << "is within " << abs_tol_ << " (max-abs) of " << format_dense(expected_);
    if (!shape_ok_)
      os << " (shape " << expected_.rows() << "x" << expected_.cols() << " expected)";
    else
      os << " (max-abs difference " << difference_ << ")";
    return os.str();
  }

 private:
  Plain expected_;
  Real abs_tol_;
  mutable bool shape_ok_ = true;
  mutable Real difference_ = 0;
};

/// Matches an Eigen dense object whose coefficients are all within abs_tol of `expected`'s.
template <class Derived>
IsApproxMatcher<typename Derived::PlainObject> IsApprox(
    const Eigen::DenseBase<Derived>& expected, typename Eigen::NumTraits<typename Derived::Scalar>::Real abs_tol) {
  return {expected.eval(), abs_tol};
}

}  // namespace gyro::testing

// Eigen matrices print on one line in Catch's messages (its default, Eigen's operator<<, puts a column
// vector's coefficients on separate lines).
namespace Catch {
template <class S, int R, int C, int O, int MR, int MC>
struct StringMaker<Eigen::Matrix<S, R, C, O, MR, MC>> {
  static std::string convert(const Eigen::Matrix<S, R, C, O, MR, MC>& m) { return gyro::testing::format_dense(m); }
};
}  // namespace Catch
