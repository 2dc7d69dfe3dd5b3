#pragma once
// A prescribed displacement d(t) and its velocity d'(t), for wall motion: none, A sin(omega t +
// phase), or any expression of t parsed with deal.II's FunctionParser (muparser syntax, e.g.
// "0.0017*sin(2*pi*30.8*t)"). The velocity of a parsed expression is its own parsed derivative when
// given, else a central difference with step 1e-7 s (error ~ 1e-14 d''' relative, below the DEM's).
#include <memory>
#include <string>

namespace airgrain {

class TimeFunction {
public:
  enum class Kind { none, sinusoidal, expression };

  static TimeFunction none();
  static TimeFunction sinusoidal(double amplitude, double angular_frequency, double phase = 0.0);
  // Throws InputError(source, entry, expression, ...) when the expression does not parse.
  static TimeFunction expression(const std::string& expr, const std::string& velocity_expr,
                                 const std::string& source, const std::string& entry);

  TimeFunction();
  ~TimeFunction();
  TimeFunction(const TimeFunction&);
  TimeFunction& operator=(const TimeFunction&);
  TimeFunction(TimeFunction&&) noexcept;
  TimeFunction& operator=(TimeFunction&&) noexcept;

  double value(double t) const;
  double derivative(double t) const;
  double second_derivative(double t) const;
  Kind kind() const { return kind_; }
  std::string describe() const;

private:
  struct Parsed;
  Kind kind_ = Kind::none;
  double amplitude_ = 0, omega_ = 0, phase_ = 0;
  std::string expr_, velocity_expr_;
  std::shared_ptr<const Parsed> parsed_;
};

} // namespace airgrain
