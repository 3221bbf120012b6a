#pragma once
//! A discrete distribution over deceleration values, sampled by inverse CDF.

#include <string>
#include <vector>

namespace platoon {

//! How a pmf is given: a table of values and probabilities, or a named shape over an even grid.
struct PmfSpec {
  enum class Shape { table, normal, uniform };
  Shape shape = Shape::normal;
  //! table: the values and their probabilities (same length, probabilities summing to 1).
  std::vector<double> values_mps2;
  std::vector<double> probabilities;
  //! normal / uniform: `count` values evenly spaced from `lower` to `upper`.
  double lower_mps2 = 4.75;
  double upper_mps2 = 9.75;
  int count = 11;
  //! normal: p_j proportional to exp(-(D_j - mean)^2 / (2 sigma^2)) (docs/MODEL.md's surrogate of
  //! Fig. 3).
  double mean_mps2 = 7.25;
  double sigma_mps2 = 1.2;
  bool operator==(const PmfSpec&) const = default;
};


//! A validated pmf ready for sampling: values ascending is not required, order is the table's.
class Pmf {
 public:
  //! Builds the pmf a spec describes; throws std::invalid_argument naming what is wrong.
  explicit Pmf(const PmfSpec& spec);

  //! The value whose CDF interval holds u in [0, 1): the first j with u < cdf_j.
  double sample(double u) const {
    const int last = static_cast<int>(cdf_.size()) - 1;
    int j = 0;
    while (j < last && !(u < cdf_[j])) ++j;
    return values_[j];
  }
  const std::vector<double>& values() const { return values_; }
  const std::vector<double>& probabilities() const { return probs_; }
  double mean() const;

 private:
  std::vector<double> values_;
  std::vector<double> probs_;
  std::vector<double> cdf_;  //!< running sums, the last forced to exactly 1
};

}  // namespace platoon
