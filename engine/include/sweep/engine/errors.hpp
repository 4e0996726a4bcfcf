#pragma once
// The engine's two kinds of failure: bad input, refused at the door (ParameterError), and
// a run whose state became unphysical (BlowUpError). In a header of their own so that the
// kernel and the checks need not include the classes that throw them.

#include <stdexcept>
#include <string>

namespace sweep::engine {

/// A parameter outside what the model allows. what() names the parameter, its value and
/// the allowed range, e.g. "dt = 0.01: must be <= t_contact/10 = 0.00103 s".
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(const std::string& parameter, double value, const std::string& allowed);
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

/// The state became unphysical: non-finite values, or an agent outside the wall ring.
class BlowUpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sweep::engine
