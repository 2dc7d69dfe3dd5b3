#include "core/time_function.h"

#include "core/input_error.h"

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>

#include <cmath>
#include <map>
#include <sstream>

namespace airgrain {

struct TimeFunction::Parsed {
  dealii::FunctionParser<1> position;
  dealii::FunctionParser<1> velocity;
  bool has_velocity = false;
  Parsed() : position(1), velocity(1) {}
};

TimeFunction::TimeFunction() = default;
TimeFunction::~TimeFunction() = default;
TimeFunction::TimeFunction(const TimeFunction&) = default;
TimeFunction& TimeFunction::operator=(const TimeFunction&) = default;
TimeFunction::TimeFunction(TimeFunction&&) noexcept = default;
TimeFunction& TimeFunction::operator=(TimeFunction&&) noexcept = default;

TimeFunction TimeFunction::none() {
  return TimeFunction();
}

TimeFunction TimeFunction::sinusoidal(double amplitude, double angular_frequency, double phase) {
  TimeFunction f;
  f.kind_ = Kind::sinusoidal;
  f.amplitude_ = amplitude;
  f.omega_ = angular_frequency;
  f.phase_ = phase;
  return f;
}

TimeFunction TimeFunction::expression(const std::string& expr, const std::string& velocity_expr,
                                      const std::string& source, const std::string& entry) {
  TimeFunction f;
  f.kind_ = Kind::expression;
  f.expr_ = expr;
  f.velocity_expr_ = velocity_expr;
  auto p = std::make_shared<Parsed>();
  const std::map<std::string, double> constants{{"pi", M_PI}};
  auto init = [&](dealii::FunctionParser<1>& fp, const std::string& e, const std::string& name) {
    try {
      fp.initialize("x,t", e, constants, /*time_dependent=*/true);
      fp.set_time(0.0);
      const double v = fp.value(dealii::Point<1>(0.0));
      (void)v;
    } catch (const std::exception& ex) {
      throw InputError(source, name, e,
                       "an expression of t in muparser syntax (sin, cos, exp, pi, +-*/^)");
    }
  };
  init(p->position, expr, entry);
  if (!velocity_expr.empty()) {
    init(p->velocity, velocity_expr, entry + " velocity");
    p->has_velocity = true;
  }
  f.parsed_ = p;
  return f;
}

double TimeFunction::value(double t) const {
  switch (kind_) {
  case Kind::none:
    return 0.0;
  case Kind::sinusoidal:
    return amplitude_ * std::sin(omega_ * t + phase_);
  case Kind::expression: {
    auto& fp = const_cast<dealii::FunctionParser<1>&>(parsed_->position);
    fp.set_time(t);
    return fp.value(dealii::Point<1>(0.0));
  }
  }
  return 0.0;
}

double TimeFunction::derivative(double t) const {
  switch (kind_) {
  case Kind::none:
    return 0.0;
  case Kind::sinusoidal:
    return amplitude_ * omega_ * std::cos(omega_ * t + phase_);
  case Kind::expression: {
    if (parsed_->has_velocity) {
      auto& fp = const_cast<dealii::FunctionParser<1>&>(parsed_->velocity);
      fp.set_time(t);
      return fp.value(dealii::Point<1>(0.0));
    }
    const double h = 1e-7;
    return (value(t + h) - value(t - h)) / (2 * h);
  }
  }
  return 0.0;
}

double TimeFunction::second_derivative(double t) const {
  switch (kind_) {
  case Kind::none:
    return 0.0;
  case Kind::sinusoidal:
    return -amplitude_ * omega_ * omega_ * std::sin(omega_ * t + phase_);
  case Kind::expression: {
    const double h = 1e-5;
    return (value(t + h) - 2 * value(t) + value(t - h)) / (h * h);
  }
  }
  return 0.0;
}

std::string TimeFunction::describe() const {
  std::ostringstream os;
  switch (kind_) {
  case Kind::none:
    os << "at rest";
    break;
  case Kind::sinusoidal:
    os << amplitude_ << " sin(" << omega_ << " t + " << phase_ << ")";
    break;
  case Kind::expression:
    os << expr_;
    break;
  }
  return os.str();
}

} // namespace airgrain
