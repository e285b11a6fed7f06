// Error hierarchy of gyrochain: every failure the library reports is one of these.
#pragma once

#include <stdexcept>
#include <string>

namespace gyrochain {

/// Base of every gyrochain error. exit_code() is the CLI's exit status for it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  /// Exit status the CLI returns for this error.
  virtual int exit_code() const noexcept { return 1; }
};

/// Bad input: a file, value or option that is missing, malformed or out of range (exit 2).
/// The message names the file or option, the JSON pointer or line, and what is wrong.
class InputError : public Error {
 public:
  explicit InputError(const std::string& what) : Error(what) {}
  /// A bad value of the caller's parameter `parameter` (the library's name for it, with its unit
  /// suffix, e.g. "sample_rate_hz"): what() is "parameter: detail". A front end that knows the
  /// parameter by another name (a CLI flag, a page field) rebuilds the message from detail().
  InputError(const std::string& parameter, const std::string& detail)
      : Error(parameter + ": " + detail), parameter_(parameter), detail_(detail) {}
  int exit_code() const noexcept override { return 2; }
  /// The parameter at fault; empty when the error is not about one parameter.
  const std::string& parameter() const noexcept { return parameter_; }
  /// What is wrong with it (the message without the parameter's name).
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string parameter_, detail_;
};

/// Numerical failure on a valid input: no convergence, a result that is not finite (exit 3). A
/// circuit the user wrote that cannot be solved is a CircuitError (circuit_error.hpp, exit 2).
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& what) : Error(what) {}
  int exit_code() const noexcept override { return 3; }
};

}  // namespace gyrochain
