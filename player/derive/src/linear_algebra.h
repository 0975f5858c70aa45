// Small dense symmetric eigenproblems (cyclic Jacobi; Golub & Van Loan 2013, §8.5).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace fala::derive {

class SymmetricMatrix {
 public:
  explicit SymmetricMatrix(std::size_t n) : n_(n), a_(n * n, 0.0) {}
  void set(std::size_t i, std::size_t j, double v) { a_[i * n_ + j] = a_[j * n_ + i] = v; }
  double at(std::size_t i, std::size_t j) const { return a_[i * n_ + j]; }
  std::size_t size() const { return n_; }
  std::vector<double>& data() { return a_; }

 private:
  std::size_t n_;
  std::vector<double> a_;
};

/// Eigenvalues and unit eigenvectors (vectors[i] belongs to values[i]).
std::pair<std::vector<double>, std::vector<std::vector<double>>> symmetricEigen(SymmetricMatrix m);

}  // namespace fala::derive
