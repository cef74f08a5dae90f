#include "l1andi/campaign/dispersion.hpp"

#include <sstream>

#include "l1andi/core/error.hpp"

namespace l1andi::campaign {

double Distribution::draw(Stream& s) const {
  switch (kind) {
    case Kind::constant:
      return value;
    case Kind::uniform:
      return min + (max - min) * s.uniform();
    case Kind::normal:
      for (int attempt = 0; attempt < 10000; ++attempt) {
        const double x = mean + sd * s.normal();
        if (!truncated || (x >= min && x <= max)) return x;
      }
      throw Error("dispersion", "truncated normal rejected 10000 draws: " + describe());
    case Kind::choice: {
      const std::size_t n = choices.size();
      const std::size_t k = std::min(n - 1, static_cast<std::size_t>(s.uniform() * n));
      return choices[k];
    }
  }
  return value;
}

std::string Distribution::describe() const {
  std::ostringstream os;
  os.precision(6);
  switch (kind) {
    case Kind::constant:
      os << "constant " << value;
      break;
    case Kind::uniform:
      os << "uniform [" << min << ", " << max << "]";
      break;
    case Kind::normal:
      os << "normal(" << mean << ", " << sd << ")";
      if (truncated) os << " in [" << min << ", " << max << "]";
      break;
    case Kind::choice:
      os << "choice {";
      for (std::size_t k = 0; k < choices.size(); ++k) os << (k ? ", " : "") << choices[k];
      os << "}";
      break;
  }
  return os.str();
}

const char* parameter_name(Parameter p) {
  static const char* const names[kParameters] = {"cg_shift_x_m",
                                                 "cg_shift_y_m",
                                                 "cg_shift_z_m",
                                                 "cg_offset_x_m",
                                                 "cg_offset_y_m",
                                                 "cg_offset_z_m",
                                                 "shift_time_s",
                                                 "shift_ramp_s",
                                                 "mass_kg",
                                                 "inertia_scale",
                                                 "actuator_bandwidth_rad_s",
                                                 "input_delay_s",
                                                 "rate_noise_sd_deg_s",
                                                 "angle_noise_sd_deg",
                                                 "command_scale"};
  return names[static_cast<int>(p)];
}

const char* parameter_unit(Parameter p) {
  static const char* const units[kParameters] = {"m",  "m", "m",     "m", "m",     "m",   "s", "s",
                                                 "kg", "1", "rad/s", "s", "deg/s", "deg", "1"};
  return units[static_cast<int>(p)];
}

Case draw_case(const Dispersions& d, std::uint64_t seed, long run) {
  Case c;
  c.run = run;
  for (int k = 0; k < kParameters; ++k) {
    if (!d.of[static_cast<std::size_t>(k)]) continue;
    Stream s(seed, static_cast<std::uint64_t>(run), static_cast<std::uint32_t>(Purpose::dispersion),
             static_cast<std::uint32_t>(k) * 4096u);
    c.value[static_cast<std::size_t>(k)] = d.of[static_cast<std::size_t>(k)]->draw(s);
  }
  return c;
}

}  // namespace l1andi::campaign
