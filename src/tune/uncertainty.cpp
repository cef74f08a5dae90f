#include "l1andi/tune/uncertainty.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "l1andi/airframe/linearise.hpp"
#include "l1andi/core/error.hpp"

namespace l1andi::tune {

void UncertaintyEstimateOptions::validate() const {
  if (!(std::isfinite(rate_max_rad_s) && rate_max_rad_s > 0.0)) {
    throw Error("rate_max_rad_s", "rate_max_rad_s must be > 0");
  }
  if (rate_levels < 1 || rate_levels > 10) {
    throw Error("rate_levels", "rate_levels must be in 1 ... 10");
  }
  if (!(std::isfinite(margin) && margin >= 0.0)) throw Error("margin", "margin must be >= 0");
  if (!(std::isfinite(cg_transit_s) && cg_transit_s > 0.0)) {
    throw Error("cg_transit_s", "cg_transit_s must be > 0");
  }
}

UncertaintyEstimate estimate_uncertainty(const airframe::AirframeModel& model,
                                         const airframe::MassProperties& nominal,
                                         const std::vector<EnvelopeTrim>& envelope,
                                         const UncertaintyEstimateOptions& o) {
  o.validate();
  if (envelope.empty()) throw Error("envelope", "the envelope has no points");
  airframe::MassProperties controller_model = nominal;
  controller_model.cg_offset_m.setZero();
  auto delta = [&](const EnvelopeTrim& e, const Vec3& omega) {
    airframe::StateVector x = e.trim.point.x;
    x.segment<3>(airframe::state_index::p) = omega;
    const airframe::Controls& u = e.trim.point.u;
    const Vec3 truth =
        airframe::plant_derivative(model, e.mass, x, u).segment<3>(airframe::state_index::p);
    const Vec3 nominal_rate = airframe::plant_derivative(model, controller_model, x, u)
                                  .segment<3>(airframe::state_index::p);
    const Mat3 G1 = airframe::nominal_rate_dynamics(model, controller_model, x, u).G1;
    return Vec3(G1.fullPivLu().solve(truth - nominal_rate));
  };

  UncertaintyEstimate out;
  out.options = o;
  std::vector<Vec3> sigma_vec;
  std::vector<double> theta;
  const int L = o.rate_levels;
  for (const EnvelopeTrim& e : envelope) {
    const Vec3 s = delta(e, Vec3::Zero());
    ++out.samples;
    const double sigma_k = s.lpNorm<Eigen::Infinity>();
    double theta_k = 0.0;
    for (int i = -L; i <= L; ++i) {
      for (int j = -L; j <= L; ++j) {
        for (int k = -L; k <= L; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          const Vec3 w = Vec3(i, j, k) * (o.rate_max_rad_s / L);
          const double d = delta(e, w).lpNorm<Eigen::Infinity>();
          ++out.samples;
          theta_k = std::max(theta_k, std::max(0.0, d - sigma_k) / w.lpNorm<Eigen::Infinity>());
        }
      }
    }
    if (sigma_vec.empty() || sigma_k > out.fit.sigma_b) {
      out.fit.sigma_b = sigma_k;
      out.sigma_point = e.name;
    }
    if (theta.empty() || theta_k > out.fit.theta_b) {
      out.fit.theta_b = theta_k;
      out.theta_point = e.name;
    }
    sigma_vec.push_back(s);
    theta.push_back(theta_k);
  }
  double sigma_span = 0.0;
  for (const Vec3& a : sigma_vec) {
    for (const Vec3& b : sigma_vec)
      sigma_span = std::max(sigma_span, (a - b).lpNorm<Eigen::Infinity>());
  }
  const auto [tmin, tmax] = std::minmax_element(theta.begin(), theta.end());
  out.fit.d_sigma = sigma_span / o.cg_transit_s;
  out.fit.d_theta = (*tmax - *tmin) / o.cg_transit_s;
  const double f = 1.0 + o.margin;
  out.bounds = {f * out.fit.theta_b, f * out.fit.sigma_b, f * out.fit.d_theta, f * out.fit.d_sigma};

  std::ostringstream os;
  os << "delta = G1^-1 (omega_dot_true - omega_dot_nominal) (docs/method.md section 5, lambda = I) at the "
     << envelope.size() << " envelope trims with the body rates on a " << (2 * L + 1)
     << "^3 grid over [-" << o.rate_max_rad_s << ", " << o.rate_max_rad_s
     << "] rad/s (surfaces at trim), " << out.samples
     << " samples; sigma_b = max |delta|_inf at zero rates, theta_b = max slope of the excess "
        "over |omega|_inf; d_sigma, d_theta = their spans over the envelope / cg_transit_s = "
     << o.cg_transit_s
     << " s (a CG that crosses the envelope no faster; an instantaneous shift "
        "is outside this assumption); all times (1 + "
     << o.margin << ")";
  out.method = os.str();
  return out;
}

}  // namespace l1andi::tune
