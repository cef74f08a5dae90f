#include "l1andi/core/error.hpp"

#include <cmath>
#include <sstream>

namespace l1andi {

std::string shape_string(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& M, const std::string& name) {
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      if (!std::isfinite(M(i, j))) {
        std::ostringstream os;
        os << "matrix " << name << " has a non-finite entry (" << M(i, j) << ") at row " << i
           << ", column " << j << " (0-based)";
        throw Error(name, os.str());
      }
    }
  }
}

void require_shape(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index rows, Eigen::Index cols,
                   const std::string& name, const std::string& why) {
  if (M.rows() != rows || M.cols() != cols) {
    throw Error(name, "matrix " + name + " is " + shape_string(M.rows(), M.cols()) + ", expected " +
                          shape_string(rows, cols) + " (" + why + ")");
  }
}

}  // namespace l1andi
