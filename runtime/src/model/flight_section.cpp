// The `flight` section of a model file (docs/model_format.md; the machinery is in reader.hpp).
#include "reader.hpp"

namespace rotor::model_io {

const std::vector<std::string> kFlightKeys = {"collective",      "thrust_coefficient", "advance_ratio",
                                              "shaft_angle",     "trim",               "weight_coefficient",
                                              "flat_plate_area", "theta_1c",           "theta_1s",
                                              "moment_target",   "trim_fields"};

void read_flight(const Reader& in, const Mapping& s, Flight& f) {
  s.check_keys(kFlightKeys);
  const Entry* collective = s.find("collective");
  const Entry* thrust = s.find("thrust_coefficient");
  if (collective && thrust) {
    const bool c_first = collective->index < thrust->index;
    const Entry& second = c_first ? *thrust : *collective;
    const Entry& first = c_first ? *collective : *thrust;
    in.fail(second.key_line, second.key,
            "conflicts with '" + first.key + "' (give the collective or the thrust, not both)");
  }
  if (const Entry* t = s.find("trim")) {
    const std::string v = choice(in, *t, {"none", "fixed", "propulsive", "wind_tunnel"});
    f.trim = v == "propulsive" ? Trim::propulsive : (v == "wind_tunnel" ? Trim::wind_tunnel : Trim::none);
  }
  if (const Entry* a = s.find("theta_1c")) f.theta_1c = angle(in, *a, kHalfPi);
  if (const Entry* a = s.find("theta_1s")) f.theta_1s = angle(in, *a, kHalfPi);
  if (const Entry* t = s.find("moment_target")) {
    f.moment_target = choice(in, *t, {"zero_hub_moments", "zero_flapping"}) == "zero_flapping"
                          ? MomentTarget::zero_flapping
                          : MomentTarget::zero_hub_moments;
  }
  if (const Entry* t = s.find("trim_fields"))
    f.trim_fields = choice(in, *t, {"all", "flap"}) == "flap" ? TrimFields::flap : TrimFields::all;
  if (collective) f.collective = angle(in, *collective, kHalfPi);
  if (thrust) f.thrust_coefficient = number_in(in, *thrust, kAnyNumber);
  f.advance_ratio = number_in(in, s.require("advance_ratio", "the advance ratio mu >= 0 (0 for hover)"), kNonNegative);
  if (const Entry* a = s.find("shaft_angle")) f.shaft_angle = angle(in, *a, kHalfPi);
  f.weight_coefficient = optional_number(in, s, "weight_coefficient", kPositive);
  f.flat_plate_area = optional_number(in, s, "flat_plate_area", kNonNegative);

  switch (f.trim) {
    case Trim::none:
      if (!collective && !thrust) {
        in.fail(s.line(), s.dotted("collective"),
                "missing required key; expected flight.collective or flight.thrust_coefficient");
      }
      if (f.advance_ratio > 0.0 && !f.shaft_angle) {
        s.require("shaft_angle", "the shaft angle, rad, in forward flight (flight.advance_ratio > 0)");
      }
      break;
    case Trim::wind_tunnel:
      if (!thrust) s.require("thrust_coefficient", "the target thrust coefficient, since flight.trim is wind_tunnel");
      s.require("shaft_angle", "the shaft angle, rad, since flight.trim is wind_tunnel");
      break;
    case Trim::propulsive:
      if (thrust) {
        in.fail(thrust->key_line, thrust->key,
                "not used with flight.trim: propulsive (the thrust follows from flight.weight_coefficient)");
      }
      s.require("weight_coefficient", "C_W/sigma > 0, since flight.trim is propulsive");
      s.require("flat_plate_area", "f/(pi R^2) >= 0, since flight.trim is propulsive");
      break;
  }
}

}  // namespace rotor::model_io
