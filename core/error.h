#pragma once
// Errors that reach the user. The app maps each kind to an exit status (contract.md):
//   InputError         -> 2  bad command line, config file, key, type or value
//   NotImplementedError-> 2  a configured feature that this build does not implement yet
//   SimulationError    -> 3  a non-finite value or a solver failure during the run

#include <stdexcept>
#include <string>

namespace tide {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class NotImplementedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tide
