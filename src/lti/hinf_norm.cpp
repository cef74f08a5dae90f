#include "l1andi/lti/hinf_norm.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "l1andi/core/error.hpp"

namespace l1andi::lti {
namespace {

struct Gains {
  double sigma = 0.0, entry = 0.0, row_sum = 0.0;
};

Gains gains_of(const Eigen::MatrixXcd& H) {
  Gains g;
  if (H.size() == 0) return g;
  const Eigen::MatrixXd mag = H.cwiseAbs();
  g.entry = mag.maxCoeff();
  g.row_sum = mag.rowwise().sum().maxCoeff();
  g.sigma = Eigen::JacobiSVD<Eigen::MatrixXcd>(H).singularValues()(0);
  return g;
}

}  // namespace

HinfResult hinf_norm(const StateSpace& sys) {
  if (sys.states() > 0) require_hurwitz(sys.A(), "H-infinity norm is infinite or undefined");
  HinfResult r;
  auto take = [&](double w, const Gains& g) {
    if (g.sigma > r.value) {
      r.value = g.sigma;
      r.peak_frequency_rad_s = w;
    }
    r.entry_peak = std::max(r.entry_peak, g.entry);
    r.row_sum_peak = std::max(r.row_sum_peak, g.row_sum);
  };
  // ω → ∞: H → D.
  take(std::numeric_limits<double>::infinity(), gains_of(sys.D().cast<std::complex<double>>()));
  if (sys.states() == 0 || sys.inputs() == 0 || sys.outputs() == 0) return r;

  auto eval = [&](double w) {
    ++r.evaluations;
    return gains_of(sys.frequency_response(w));
  };
  // Grid: 0, the modes' |λ| and |Im λ|, and 60 points per decade over the modal range ×/÷ 1e3.
  Eigen::EigenSolver<Eigen::MatrixXd> es(sys.A(), false);
  std::vector<double> grid{0.0};
  double wmin = std::numeric_limits<double>::infinity(), wmax = 0.0;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
    const double mag = std::abs(es.eigenvalues()(k));
    grid.push_back(mag);
    grid.push_back(std::abs(es.eigenvalues()(k).imag()));
    wmin = std::min(wmin, mag);
    wmax = std::max(wmax, mag);
  }
  const double lo = std::log10(wmin) - 3.0, hi = std::log10(wmax) + 3.0;
  const int npts = static_cast<int>(std::ceil((hi - lo) * 60.0)) + 1;
  for (int k = 0; k < npts; ++k) grid.push_back(std::pow(10.0, lo + (hi - lo) * k / (npts - 1)));
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  std::vector<double> sig(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const Gains g = eval(grid[k]);
    sig[k] = g.sigma;
    take(grid[k], g);
  }
  // Golden-section refinement of σ_max on the brackets of the 5 largest local maxima.
  std::vector<std::size_t> peaks;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const bool left = k == 0 || sig[k] >= sig[k - 1];
    const bool right = k + 1 == grid.size() || sig[k] >= sig[k + 1];
    if (left && right) peaks.push_back(k);
  }
  std::sort(peaks.begin(), peaks.end(), [&](auto a, auto b) { return sig[a] > sig[b]; });
  if (peaks.size() > 5) peaks.resize(5);
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (std::size_t k : peaks) {
    double a = grid[k == 0 ? 0 : k - 1], b = grid[std::min(k + 1, grid.size() - 1)];
    double c = b - golden * (b - a), d = a + golden * (b - a);
    Gains gc = eval(c), gd = eval(d);
    take(c, gc);
    take(d, gd);
    for (int it = 0; it < 80 && (b - a) > 1e-13 * std::max(1.0, b); ++it) {
      if (gc.sigma > gd.sigma) {
        b = d, d = c, gd = gc;
        c = b - golden * (b - a);
        gc = eval(c);
        take(c, gc);
      } else {
        a = c, c = d, gc = gd;
        d = a + golden * (b - a);
        gd = eval(d);
        take(d, gd);
      }
    }
  }
  return r;
}

}  // namespace l1andi::lti
